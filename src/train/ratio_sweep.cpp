// The ratio sweep: a seed's shared phase 1, the cells, resuming, and each cell's score.
#include "vqgrasp/train/ratio_sweep.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/report.hpp"
#include "vqgrasp/train/run_folder.hpp"

namespace vqgrasp::train {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {
using Clock = std::chrono::steady_clock;
const char* const kCellResult = "result.json";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

std::string sweep_cell_json(const SweepCell& c) {
  return json{{"model", c.model},
              {"ratio", c.ratio},
              {"seed", c.seed},
              {"accuracy", c.accuracy},
              {"ci95", {c.ci_low, c.ci_high}},
              {"images", c.images},
              {"successes", c.successes},
              {"labelled_images", c.labelled_images},
              {"best_val_accuracy", c.best_val_accuracy},
              {"seconds", c.seconds}}
      .dump();
}

namespace {
SweepCell parse_cell(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    SweepCell c;
    c.model = j.at("model").get<std::string>();
    c.ratio = j.at("ratio").get<double>();
    c.seed = j.at("seed").get<std::uint64_t>();
    c.accuracy = j.at("accuracy").get<double>();
    c.ci_low = j.at("ci95").at(0).get<double>();
    c.ci_high = j.at("ci95").at(1).get<double>();
    c.images = j.at("images").get<std::size_t>();
    c.successes = j.at("successes").get<std::size_t>();
    c.labelled_images = j.at("labelled_images").get<std::size_t>();
    c.best_val_accuracy = j.at("best_val_accuracy").get<double>();
    c.seconds = j.at("seconds").get<double>();
    return c;
  } catch (const json::exception& e) {
    throw FileError(source, std::string("not a sweep cell result: ") + e.what());
  }
}

SweepCell read_cell(const fs::path& path) {
  std::ifstream in(path);
  return parse_cell(std::string(std::istreambuf_iterator<char>(in), {}), path.string());
}

// Trains into `dir`, or resumes the run cut off there.
TrainingRun train_or_resume(const data::GraspDataset& dataset,
                            const std::vector<std::size_t>& train, const TrainOptions& options,
                            const fs::path& dir) {
  RunOutput output;
  output.dir = dir;
  if (fs::exists(dir / kLastCheckpoint)) return resume_two_phase(dataset, train, output);
  return train_two_phase(dataset, train, options, output);
}

std::string ratio_text(double ratio) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", ratio);
  return text;
}
}  // namespace

fs::path cell_folder(const fs::path& out, const std::string& model, double ratio,
                     std::uint64_t seed) {
  return out / (model + "-ratio" + ratio_text(ratio) + "-seed" + std::to_string(seed));
}

fs::path pretrain_folder(const fs::path& out, std::uint64_t seed) {
  return out / ("pretrain-seed" + std::to_string(seed));
}

namespace {
// The options of one cell's run: phase 2 of `model` at `ratio`, a cascade from `vqvae`.
TrainOptions cell_options(const SweepOptions& options, const json& base_options,
                          const std::string& model, double ratio, std::uint64_t seed,
                          const fs::path& vqvae) {
  TrainOptions o = options.train;
  o.model = model;
  o.labelled_ratio = ratio;
  o.seed = seed;
  const models::ModelEntry* entry = models::find_model(model);
  if (entry->has_pretraining()) {
    o.pretrained = vqvae;
    json cascade = base_options;
    const std::string& grasp = entry->cascade_grasp_network;
    for (auto it = cascade.begin(); it != cascade.end();)
      it = it.key() == "vqvae" || it.key() == grasp ? std::next(it) : cascade.erase(it);
    o.model_options = cascade.dump();
  } else {
    o.model_options = base_options.value(model, json::object()).dump();
  }
  return o;
}

// Trains (or resumes) the cell in `dir` and scores its best checkpoint on the test images.
SweepCell train_cell(const data::GraspDataset& dataset, const data::Split& split,
                     const TrainOptions& o, const fs::path& dir) {
  const auto start = Clock::now();
  const TrainingRun run = train_or_resume(dataset, split.train, o, dir);
  const detect::GraspDetector detector(dir / kBestCheckpoint);
  const detect::Evaluation e =
      detect::evaluate(dataset, split.test, [&](const data::Sample& sample) {
        return std::optional<detect::ImagePrediction>(detect::detect_sample(detector, sample));
      });
  SweepCell cell{o.model,
                 o.labelled_ratio,
                 o.seed,
                 e.summary.accuracy,
                 e.summary.ci95.low,
                 e.summary.ci95.high,
                 static_cast<std::size_t>(e.summary.images),
                 static_cast<std::size_t>(e.summary.successes),
                 run.partition.labelled.size(),
                 run.best_val_accuracy,
                 seconds_since(start)};
  write_text_atomically(dir / kCellResult, sweep_cell_json(cell) + "\n");
  return cell;
}

// One cell of the sweep, in sweep order (seed, model, ratio).
struct CellPlace {
  std::string model;
  double ratio;
  std::uint64_t seed;
};

// Rank 0: every rank's cells, put back in sweep order (cell i was rank i % ranks' j-th).
std::vector<SweepCell> gather_cells(const std::vector<SweepCell>& mine, std::size_t total,
                                    const Communicator& ranks) {
  json texts = json::array();
  for (const SweepCell& c : mine) texts.push_back(sweep_cell_json(c));
  const std::vector<std::string> gathered = ranks.gather_to_root(texts.dump());
  std::vector<SweepCell> cells;
  if (!ranks.is_root()) return cells;
  std::vector<json> per_rank;
  for (const std::string& text : gathered) per_rank.push_back(json::parse(text));
  const auto n = static_cast<std::size_t>(ranks.size());
  for (std::size_t i = 0; i < total; ++i)
    cells.push_back(
        parse_cell(per_rank[i % n].at(i / n).get<std::string>(), "rank " + std::to_string(i % n)));
  return cells;
}
}  // namespace

SweepResult run_sweep(const data::GraspDataset& dataset, const data::Split& split,
                      const SweepOptions& options, const fs::path& out,
                      const SweepCallback& on_cell, const Communicator& ranks) {
  bool any_cascade = false;
  for (const std::string& name : options.models) {
    const models::ModelEntry* entry = models::find_model(name);
    if (!entry || !entry->is_grasp_model)
      throw ValueError("sweep: '" + name + "' is not a grasp model (" +
                       models::join_names(models::model_names(true)) + ")");
    any_cascade = any_cascade || entry->has_pretraining();
  }
  for (const double r : options.ratios)
    if (!(r > 0 && r <= 1))
      throw ValueError("sweep: labelled ratio " + std::to_string(r) + " is not in (0, 1]");
  if (options.seeds < 1) throw ValueError("sweep: at least one seed");
  if (split.test.empty()) throw ValueError("sweep: the split has no test images");
  const json base_options =
      json::parse(options.train.model_options.empty() ? "{}" : options.train.model_options);
  const json vqvae_options = base_options.value("vqvae", json::object());
  fs::create_directories(out);
  const auto rank = static_cast<std::size_t>(ranks.rank());
  const auto rank_count = static_cast<std::size_t>(ranks.size());
  const std::string who = ranks.size() > 1 ? "sweep rank " + std::to_string(rank) : "sweep";

  // Phase 1 once per seed, on every training image (seed s on rank (s - 1) % ranks), before
  // any cell: every cascade cell of the seed starts from it.
  SweepResult result;
  for (int s = 1; s <= options.seeds && any_cascade; ++s) {
    const auto seed = static_cast<std::uint64_t>(s);
    const fs::path dir = pretrain_folder(out, seed);
    if ((seed - 1) % rank_count == rank && !fs::exists(dir / kPretrainedCheckpoint)) {
      TrainOptions o = options.train;
      o.model = "rggcnn2";
      o.model_options = json{{"vqvae", vqvae_options}}.dump();
      o.seed = seed;
      o.pretrain_only = true;
      // Each line in one write: the ranks share stderr, and a line written piecewise can have
      // another rank's line land inside it.
      std::cerr << who + ": phase 1 for seed " + std::to_string(seed) + " on " +
                       std::to_string(split.train.size()) + " training images\n";
      train_or_resume(dataset, split.train, o, dir);
    }
  }
  ranks.barrier();
  for (int s = 1; s <= options.seeds && any_cascade; ++s) {
    const auto seed = static_cast<std::uint64_t>(s);
    const fs::path vqvae = pretrain_folder(out, seed) / kPretrainedCheckpoint;
    const models::CheckpointInfo info = models::read_checkpoint_info(vqvae);
    double seconds = 0;
    const auto history = info.extra.find("history");
    if (history != info.extra.end())
      for (const EpochRecord& r : history_from_json(history->second, vqvae.string()))
        seconds += r.seconds;
    result.pretrain_seconds.emplace_back(seed, seconds);
  }

  // The cells, cell i on rank i % ranks.
  std::vector<CellPlace> places;
  for (int s = 1; s <= options.seeds; ++s)
    for (const std::string& model : options.models)
      for (const double ratio : options.ratios)
        places.push_back({model, ratio, static_cast<std::uint64_t>(s)});
  const std::size_t total = places.size();
  const std::size_t mine = (total + rank_count - 1 - rank) / rank_count;
  std::size_t done = 0, trained_here = 0;
  double trained_seconds = 0;
  for (std::size_t i = rank; i < total; i += rank_count) {
    const CellPlace& place = places[i];
    const fs::path dir = cell_folder(out, place.model, place.ratio, place.seed);
    const std::string name =
        place.model + " ratio " + ratio_text(place.ratio) + " seed " + std::to_string(place.seed);
    if (fs::exists(dir / kCellResult)) {
      result.cells.push_back(read_cell(dir / kCellResult));
    } else {
      std::cerr << who + ": cell " + std::to_string(i + 1) + "/" + std::to_string(total) + ": " +
                       name + "\n";
      const fs::path vqvae = pretrain_folder(out, place.seed) / kPretrainedCheckpoint;
      result.cells.push_back(train_cell(
          dataset, split,
          cell_options(options, base_options, place.model, place.ratio, place.seed, vqvae), dir));
      trained_seconds += result.cells.back().seconds;
      ++trained_here;
    }
    ++done;
    const double eta = trained_here > 0 ? trained_seconds / static_cast<double>(trained_here) *
                                              static_cast<double>(mine - done)
                                        : 0;
    char line[200];
    std::snprintf(line, sizeof line,
                  "%s: %zu/%zu cells done; %s: %.1f%% on %zu test images; sweep ETA %d:%02d\n",
                  who.c_str(), done, mine, name.c_str(), 100 * result.cells.back().accuracy,
                  result.cells.back().images, static_cast<int>(eta) / 60,
                  static_cast<int>(eta) % 60);
    std::cerr << line;
    if (on_cell && rank_count == 1) on_cell(result);
  }
  if (rank_count > 1) {
    result.cells = gather_cells(result.cells, total, ranks);
    if (on_cell && ranks.is_root()) on_cell(result);
  }
  return result;
}

}  // namespace vqgrasp::train
