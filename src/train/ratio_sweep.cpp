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
SweepCell read_cell(const fs::path& path) {
  try {
    std::ifstream in(path);
    const json j = json::parse(in);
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
    throw FileError(path.string(), std::string("not a sweep cell result: ") + e.what());
  }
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

SweepResult run_sweep(const data::GraspDataset& dataset, const data::Split& split,
                      const SweepOptions& options, const fs::path& out,
                      const SweepCallback& on_cell) {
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

  SweepResult result;
  const std::size_t total =
      options.models.size() * options.ratios.size() * static_cast<std::size_t>(options.seeds);
  std::size_t done = 0, trained_here = 0;
  double trained_seconds = 0;
  for (int s = 1; s <= options.seeds; ++s) {
    const auto seed = static_cast<std::uint64_t>(s);
    fs::path vqvae;
    if (any_cascade) {  // phase 1 once for this seed, on every training image
      const fs::path dir = pretrain_folder(out, seed);
      vqvae = dir / kPretrainedCheckpoint;
      if (!fs::exists(vqvae)) {
        TrainOptions o = options.train;
        o.model = "rggcnn2";
        o.model_options = json{{"vqvae", vqvae_options}}.dump();
        o.seed = seed;
        o.pretrain_only = true;
        std::cerr << "sweep: phase 1 for seed " << seed << " on " << split.train.size()
                  << " training images\n";
        train_or_resume(dataset, split.train, o, dir);
      }
      const models::CheckpointInfo info = models::read_checkpoint_info(vqvae);
      double seconds = 0;
      const auto history = info.extra.find("history");
      if (history != info.extra.end())
        for (const EpochRecord& r : history_from_json(history->second, vqvae.string()))
          seconds += r.seconds;
      result.pretrain_seconds.emplace_back(seed, seconds);
    }
    for (const std::string& model : options.models) {
      const models::ModelEntry* entry = models::find_model(model);
      for (const double ratio : options.ratios) {
        const fs::path dir = cell_folder(out, model, ratio, seed);
        const std::string name =
            model + " ratio " + ratio_text(ratio) + " seed " + std::to_string(seed);
        if (fs::exists(dir / kCellResult)) {
          result.cells.push_back(read_cell(dir / kCellResult));
        } else {
          const auto start = Clock::now();
          TrainOptions o = options.train;
          o.model = model;
          o.labelled_ratio = ratio;
          o.seed = seed;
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
          std::cerr << "sweep: cell " << done + 1 << "/" << total << ": " << name << "\n";
          const TrainingRun run = train_or_resume(dataset, split.train, o, dir);
          const detect::GraspDetector detector(dir / kBestCheckpoint);
          const detect::Evaluation e =
              detect::evaluate(dataset, split.test, [&](const data::Sample& sample) {
                return std::optional<detect::ImagePrediction>(
                    detect::detect_sample(detector, sample));
              });
          SweepCell cell{model,
                         ratio,
                         seed,
                         e.summary.accuracy,
                         e.summary.ci95.low,
                         e.summary.ci95.high,
                         static_cast<std::size_t>(e.summary.images),
                         static_cast<std::size_t>(e.summary.successes),
                         run.partition.labelled.size(),
                         run.best_val_accuracy,
                         seconds_since(start)};
          write_text_atomically(dir / kCellResult, sweep_cell_json(cell) + "\n");
          result.cells.push_back(cell);
          trained_seconds += cell.seconds;
          ++trained_here;
        }
        ++done;
        const double eta = trained_here > 0 ? trained_seconds / static_cast<double>(trained_here) *
                                                  static_cast<double>(total - done)
                                            : 0;
        char line[160];
        std::snprintf(line, sizeof line,
                      "sweep: %zu/%zu cells done; %s: %.1f%% on %zu test images; sweep ETA "
                      "%d:%02d\n",
                      done, total, name.c_str(), 100 * result.cells.back().accuracy,
                      result.cells.back().images, static_cast<int>(eta) / 60,
                      static_cast<int>(eta) % 60);
        std::cerr << line;
        if (on_cell) on_cell(result);
      }
    }
  }
  return result;
}

}  // namespace vqgrasp::train
