// The ratio sweep: a seed's shared phase 1, the cells, resuming, and each cell's score.
#include "vqgrasp/train/ratio_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <tuple>

#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/detect/uncertainty.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/build_info.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/options_json.hpp"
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

// The options that decide a run's result: all but its worker count and where its VQ-VAE lies
// (a sweep's folder may move).
json deciding_options(const TrainOptions& o) {
  json j = json::parse(options_json(o));
  j.erase("workers");
  j.erase("pretrained");
  return j;
}

// Of those, the ones phase 1 uses: phase 2's and the grasp network's are left out, so that cells
// trained with other phase-2 settings can still share it.
json phase1_options(const TrainOptions& o) {
  json j = deciding_options(o);
  for (const char* key :
       {"model", "labelled_ratio", "labelled_first", "grasp_epochs", "grasp_learning_rate",
        "width_loss", "patience", "match_decoder_scale", "pretrain_only"})
    j.erase(key);
  j["model_options"] = json{{"vqvae", j.at("model_options").value("vqvae", json::object())}};
  return j;
}

// FileError naming `file` when the options it recorded differ from those asked for now.
void check_options(const json& recorded, const json& requested, const fs::path& file) {
  if (recorded == requested) return;
  for (auto it = requested.begin(); it != requested.end(); ++it) {
    const auto there = recorded.find(it.key());
    if (there == recorded.end() || *there != it.value())
      throw FileError(file.string(), "finished with other options: '" + it.key() + "' is " +
                                         (there == recorded.end() ? "missing" : there->dump()) +
                                         " there and " + it.value().dump() +
                                         " now; use another --out, or remove the folder to "
                                         "train it again");
  }
  for (auto it = recorded.begin(); it != recorded.end(); ++it)
    if (!requested.contains(it.key()))
      throw FileError(file.string(), "finished with other options: it has '" + it.key() +
                                         "', which is not asked for now");
}

// FileError naming `file` when the finished cell was scored on other images than the fold's test
// images (another dataset, or another number of folds).
void check_test_images(const SweepCell& cell, const data::GraspDataset& dataset,
                       const std::vector<std::size_t>& test, const fs::path& file) {
  bool same = cell.per_image.size() == test.size();
  for (std::size_t k = 0; same && k < test.size(); ++k)
    same = cell.per_image[k].id == data::image_id(dataset[test[k]]);
  if (!same)
    throw FileError(
        file.string(),
        "was scored on other test images than this fold's " + std::to_string(test.size()) +
            " (another dataset, number of folds or fold assignment); use another --out");
}

json outcomes_json(const std::vector<ImageOutcome>& outcomes) {
  json images = json::array();
  for (const ImageOutcome& o : outcomes) images.push_back({{"id", o.id}, {"success", o.success}});
  return images;
}

std::size_t count_successes(const std::vector<ImageOutcome>& outcomes) {
  return static_cast<std::size_t>(std::count_if(outcomes.begin(), outcomes.end(),
                                                [](const ImageOutcome& o) { return o.success; }));
}

std::vector<ImageOutcome> parse_outcomes(const json& images) {
  std::vector<ImageOutcome> outcomes;
  for (const json& o : images)
    outcomes.push_back({o.at("id").get<std::string>(), o.at("success").get<bool>()});
  return outcomes;
}
}  // namespace

std::string sweep_cell_json(const SweepCell& c) {
  json j{{"model", c.model},
         {"ratio", c.ratio},
         {"seed", c.seed},
         {"fold", c.fold},
         {"accuracy", c.accuracy},
         {"ci95", {c.ci_low, c.ci_high}},
         {"images", c.images},
         {"successes", c.successes},
         {"labelled_images", c.labelled_images},
         {"best_val_accuracy", c.best_val_accuracy},
         {"grasp_epochs", c.grasp_epochs},
         {"seconds", c.seconds},
         {"per_image", outcomes_json(c.per_image)}};
  if (const std::optional<CalibratedScores>& k = c.calibrated)
    j["calibrated"] = {{"width_calibration", k->width_calibration},
                       {"accuracy", k->accuracy},
                       {"ci95", {k->ci_low, k->ci_high}},
                       {"successes", k->successes},
                       {"per_image", outcomes_json(k->per_image)}};
  if (!c.options.empty()) j["options"] = json::parse(c.options);
  j["scored_from"] = c.scored_from;
  if (!c.out_of_domain.empty()) j["out_of_domain"] = c.out_of_domain;
  if (!c.binary.empty()) j["binary"] = c.binary;
  if (!c.checkpoints.empty()) {
    json checkpoints = json::array();
    for (const CheckpointScores& k : c.checkpoints)
      checkpoints.push_back({{"name", k.name},
                             {"epoch", k.epoch},
                             {"successes", k.successes},
                             {"per_image", outcomes_json(k.per_image)},
                             {"out_of_domain_successes", k.out_of_domain_successes},
                             {"out_of_domain_per_image", outcomes_json(k.out_of_domain)}});
    j["checkpoints"] = checkpoints;
  }
  return j.dump();
}

std::string snapshot_name(int epoch) {
  return "epoch" + std::to_string(epoch);
}

namespace {
SweepCell parse_cell(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    SweepCell c;
    c.model = j.at("model").get<std::string>();
    c.ratio = j.at("ratio").get<double>();
    c.seed = j.at("seed").get<std::uint64_t>();
    c.fold = j.at("fold").get<int>();
    c.accuracy = j.at("accuracy").get<double>();
    c.ci_low = j.at("ci95").at(0).get<double>();
    c.ci_high = j.at("ci95").at(1).get<double>();
    c.images = j.at("images").get<std::size_t>();
    c.successes = j.at("successes").get<std::size_t>();
    c.labelled_images = j.at("labelled_images").get<std::size_t>();
    c.best_val_accuracy = j.at("best_val_accuracy").get<double>();
    c.grasp_epochs = j.at("grasp_epochs").get<int>();
    c.seconds = j.at("seconds").get<double>();
    c.per_image = parse_outcomes(j.at("per_image"));
    if (j.contains("calibrated")) {
      const json& k = j.at("calibrated");
      c.calibrated = CalibratedScores{
          k.at("width_calibration").get<double>(), k.at("accuracy").get<double>(),
          k.at("ci95").at(0).get<double>(),        k.at("ci95").at(1).get<double>(),
          k.at("successes").get<std::size_t>(),    parse_outcomes(k.at("per_image"))};
    }
    if (j.contains("options")) c.options = j.at("options").dump();
    c.scored_from = j.value("scored_from", "best");
    c.out_of_domain = j.value("out_of_domain", "");
    c.binary = j.value("binary", "");
    for (const json& k : j.value("checkpoints", json::array())) {
      CheckpointScores scores{k.at("name").get<std::string>(),
                              k.at("epoch").get<int>(),
                              k.at("successes").get<std::size_t>(),
                              parse_outcomes(k.at("per_image")),
                              k.at("out_of_domain_successes").get<std::size_t>(),
                              parse_outcomes(k.at("out_of_domain_per_image"))};
      if (scores.per_image.size() != c.images ||
          count_successes(scores.per_image) != scores.successes ||
          count_successes(scores.out_of_domain) != scores.out_of_domain_successes)
        throw FileError(source, "not a sweep cell result: checkpoint '" + scores.name +
                                    "' has outcomes that do not add up to its counts");
      c.checkpoints.push_back(std::move(scores));
    }
    for (const std::size_t outcomes :
         {c.per_image.size(), c.calibrated ? c.calibrated->per_image.size() : c.images})
      if (outcomes != c.images)
        throw FileError(source, "not a sweep cell result: " + std::to_string(c.images) +
                                    " images but " + std::to_string(outcomes) +
                                    " per-image outcomes");
    return c;
  } catch (const json::exception& e) {
    throw FileError(source, std::string("not a sweep cell result: ") + e.what());
  }
}

SweepCell read_cell(const fs::path& path) {
  std::ifstream in(path);
  return parse_cell(std::string(std::istreambuf_iterator<char>(in), {}), path.string());
}

using OptionsView = json (*)(const TrainOptions&);

// Trains into `dir` (with snapshots after `snapshot_epochs`), or resumes the run cut off there:
// FileError naming its last checkpoint when
// that run's options, seen through `deciding`, differ from `options`.
TrainingRun train_or_resume(const data::GraspDataset& dataset,
                            const std::vector<std::size_t>& train, const TrainOptions& options,
                            const fs::path& dir, OptionsView deciding,
                            const std::vector<int>& snapshot_epochs = {}) {
  RunOutput output;
  output.dir = dir;
  output.snapshot_epochs = snapshot_epochs;
  const fs::path last = dir / kLastCheckpoint;
  if (!fs::exists(last)) return train_two_phase(dataset, train, options, output);
  const models::CheckpointInfo info = models::read_checkpoint_info(last);
  const auto recorded = info.extra.find("train_options");
  if (recorded == info.extra.end())
    throw FileError(last.string(), "was not written by a training run (no 'train_options')");
  check_options(deciding(options_from_json(recorded->second, last.string())), deciding(options),
                last);
  return resume_two_phase(dataset, train, output);
}

std::string ratio_text(double ratio) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", ratio);
  return text;
}
}  // namespace

namespace {
// The cell's figures (images, successes, accuracy and its Wilson interval) from `per_image`.
void set_figures(SweepCell& c, const std::vector<ImageOutcome>& per_image) {
  c.per_image = per_image;
  c.images = per_image.size();
  c.successes = count_successes(per_image);
  c.accuracy = c.images > 0 ? static_cast<double>(c.successes) / static_cast<double>(c.images) : 0;
  const grasp::Interval ci =
      grasp::wilson_interval(static_cast<int>(c.successes), static_cast<int>(c.images));
  c.ci_low = ci.low;
  c.ci_high = ci.high;
}
}  // namespace

SweepCell scored_from(const SweepCell& cell, const std::string& name) {
  if (cell.scored_from == name) return cell;
  const auto k = std::find_if(cell.checkpoints.begin(), cell.checkpoints.end(),
                              [&](const CheckpointScores& c) { return c.name == name; });
  if (k == cell.checkpoints.end())
    throw ValueError("sweep: cell " +
                     cell_folder({}, cell.model, cell.ratio, cell.seed, cell.fold).string() +
                     " did not score its checkpoint '" + name + "'");
  SweepCell c = cell;
  c.scored_from = name;
  set_figures(c, k->per_image);
  if (name != "best") c.calibrated.reset();  // the best checkpoint's calibration
  return c;
}

SweepResult out_of_domain_view(const SweepResult& result) {
  SweepResult view;
  view.pretrain = result.pretrain;
  for (const SweepCell& cell : result.cells) {
    const auto k =
        std::find_if(cell.checkpoints.begin(), cell.checkpoints.end(),
                     [&](const CheckpointScores& c) { return c.name == cell.scored_from; });
    if (cell.out_of_domain.empty() || k == cell.checkpoints.end()) continue;
    SweepCell c = cell;
    set_figures(c, k->out_of_domain);
    c.calibrated.reset();
    view.cells.push_back(std::move(c));
  }
  return view;
}

const std::vector<double>& SweepOptions::ratios_of(const std::string& model) const {
  const auto it = model_ratios.find(model);
  return it == model_ratios.end() ? ratios : it->second;
}

bool same_ratio(double a, double b) {
  return std::abs(a - b) < 1e-9;
}

namespace {
std::string fold_suffix(int fold) {
  return fold > 0 ? "-fold" + std::to_string(fold) : "";
}
}  // namespace

fs::path cell_folder(const fs::path& out, const std::string& model, double ratio,
                     std::uint64_t seed, int fold) {
  return out / (model + "-ratio" + ratio_text(ratio) + "-seed" + std::to_string(seed) +
                fold_suffix(fold));
}

fs::path pretrain_folder(const fs::path& out, std::uint64_t seed, int fold) {
  return out / ("pretrain-seed" + std::to_string(seed) + fold_suffix(fold));
}

SweepResult read_sweep_folder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "not a sweep folder (no such folder)");
  SweepResult result;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::path file = entry.path() / "result.json";
    if (!entry.is_directory() || !fs::exists(file) ||
        entry.path().filename().string().rfind("pretrain-", 0) == 0)
      continue;
    SweepCell cell = read_cell(file);
    const fs::path own = cell_folder({}, cell.model, cell.ratio, cell.seed, cell.fold);
    if (own != entry.path().filename())
      throw FileError(file.string(), "is the result of cell " + own.string() + ", not of " +
                                         entry.path().filename().string());
    result.cells.push_back(std::move(cell));
  }
  if (result.cells.empty()) throw FileError(dir.string(), "holds no finished sweep cell");
  std::sort(result.cells.begin(), result.cells.end(), [](const SweepCell& a, const SweepCell& b) {
    return std::tie(a.seed, a.fold, a.model, a.ratio) < std::tie(b.seed, b.fold, b.model, b.ratio);
  });
  return result;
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

// The images a cell of `o` on `fold` labels first under `next`: the labelled images of the cell
// it follows, then the others that cell's last checkpoint is least sure of. FileError naming
// that cell's result.json when it was tested on other images or trained with other options (its
// labelled images would not be the ones recomputed here).
std::vector<std::string> labelled_next(const data::GraspDataset& dataset, const data::Split& fold,
                                       const TrainOptions& o, const SweepOptions::LabelNext& next,
                                       int fold_number) {
  TrainOptions before = o;
  before.labelled_ratio = next.ratio;
  before.labelled_first.clear();
  const fs::path dir = cell_folder(next.sweep, o.model, next.ratio, o.seed, fold_number);
  const fs::path file = dir / kCellResult;
  const SweepCell cell = read_cell(file);
  check_test_images(cell, dataset, fold.test, file);
  if (cell.options.empty())
    throw FileError(file.string(),
                    "records no training options, so its labelled images are "
                    "not known");
  check_options(json::parse(cell.options), deciding_options(before), file);
  const RunImages images = run_images(dataset, fold.train, before);
  const detect::GraspDetector detector(dir / kLastCheckpoint);
  std::vector<std::string> ids;
  for (const std::size_t i : images.partition.labelled) ids.push_back(data::image_id(dataset[i]));
  for (const std::size_t i :
       detect::least_sure_first(detector, dataset, images.partition.unlabelled))
    ids.push_back(data::image_id(dataset[i]));
  return ids;
}

// What scores each cell's checkpoints: the fold's test images, and every image of the
// out-of-domain set when there is one.
struct CellScoring {
  const data::GraspDataset& dataset;
  const data::Split& fold;
  const data::GraspDataset* out_of_domain;
};

std::vector<ImageOutcome> outcomes_of(const detect::Evaluation& e) {
  std::vector<ImageOutcome> outcomes;
  for (const detect::ImageResult& image : e.images)
    outcomes.push_back({data::image_id(image.folder, image.id), image.score.success});
  return outcomes;
}

// The checkpoint at `path` scored with the widths raw (Table 1's figures).
CheckpointScores score_checkpoint(const fs::path& path, const std::string& name, int epoch,
                                  const CellScoring& scoring) {
  detect::DetectorOptions raw_widths;
  raw_widths.width_calibration = 1;
  const detect::GraspDetector detector(path, raw_widths);
  const detect::Evaluation e =
      detect::evaluate(scoring.dataset, scoring.fold.test, detect::detector_predictor(detector));
  CheckpointScores k;
  k.name = name;
  k.epoch = epoch;
  k.per_image = outcomes_of(e);
  k.successes = count_successes(k.per_image);
  if (scoring.out_of_domain) {
    std::vector<std::size_t> every(scoring.out_of_domain->size());
    std::iota(every.begin(), every.end(), std::size_t{0});
    const detect::Evaluation o =
        detect::evaluate(*scoring.out_of_domain, every, detect::detector_predictor(detector));
    k.out_of_domain = outcomes_of(o);
    k.out_of_domain_successes = count_successes(k.out_of_domain);
  }
  return k;
}

// Trains (or resumes) the cell in `dir` on the fold's training images and scores its best and
// last checkpoints and its snapshots (the widths raw), the best one also with its stored width
// calibration; `options.score_checkpoint` gives the cell's figures. Its wall time is its epochs'
// (those before a resumption included) and the scoring's.
SweepCell train_cell(const CellScoring& scoring, int fold_number, const TrainOptions& o,
                     const SweepOptions& options, const fs::path& dir) {
  const TrainingRun run = train_or_resume(scoring.dataset, scoring.fold.train, o, dir,
                                          deciding_options, options.snapshot_epochs);
  const auto start = Clock::now();
  SweepCell cell;
  cell.model = o.model;
  cell.ratio = o.labelled_ratio;
  cell.seed = o.seed;
  cell.fold = fold_number;
  cell.options = deciding_options(o).dump();
  cell.binary = build_info().commit;
  cell.images = scoring.fold.test.size();
  cell.labelled_images = run.partition.labelled.size();
  cell.best_val_accuracy = run.best_val_accuracy;
  for (const EpochRecord& r : run.history) {
    cell.grasp_epochs += r.phase == "grasp" ? 1 : 0;
    cell.seconds += r.seconds;
  }
  if (scoring.out_of_domain)
    cell.out_of_domain = scoring.out_of_domain->root().lexically_normal().filename().string();
  const fs::path best = dir / kBestCheckpoint;
  cell.checkpoints.push_back(score_checkpoint(
      best, "best", static_cast<int>(models::read_checkpoint_info(best).epoch), scoring));
  cell.checkpoints.push_back(
      score_checkpoint(dir / kLastCheckpoint, "last", cell.grasp_epochs, scoring));
  for (const int epoch : options.snapshot_epochs)
    cell.checkpoints.push_back(
        score_checkpoint(snapshot_path(dir, epoch), snapshot_name(epoch), epoch, scoring));
  // The best checkpoint again with the width calibration it stores.
  const detect::GraspDetector calibrated(best);
  const detect::Evaluation k =
      detect::evaluate(scoring.dataset, scoring.fold.test, detect::detector_predictor(calibrated));
  cell.calibrated = CalibratedScores{calibrated.options().width_calibration,
                                     k.summary.accuracy,
                                     k.summary.ci95.low,
                                     k.summary.ci95.high,
                                     static_cast<std::size_t>(k.summary.successes),
                                     outcomes_of(k)};
  cell.scored_from = "";  // scored_from() below fills the figures in from the checkpoint
  cell = scored_from(cell, options.score_checkpoint);
  cell.seconds += seconds_since(start);
  write_text_atomically(dir / kCellResult, sweep_cell_json(cell) + "\n");
  return cell;
}

// One cell of the sweep, in sweep order (seed, fold, model, ratio).
struct CellPlace {
  std::string model;
  double ratio;
  std::uint64_t seed;
  int fold;  // 0 for the one split
};

// FileError naming the result.json of the first cell `next` follows that has not finished, so
// that a sweep that cannot label its cells writes nothing.
void check_followed_cells(const std::vector<CellPlace>& places,
                          const SweepOptions::LabelNext& next) {
  for (const CellPlace& p : places) {
    const fs::path file =
        cell_folder(next.sweep, p.model, next.ratio, p.seed, p.fold) / kCellResult;
    if (!fs::exists(file))
      throw FileError(file.string(),
                      "is missing: the cell whose network chooses the images to label next has "
                      "not finished");
  }
}

// One phase 1 (seed, fold), in sweep order, and whether a cascade cell still needs it.
struct PretrainPlace {
  std::uint64_t seed;
  int fold;
  bool needed = false;
};

// The rank of each cell: in sweep order, each to the rank with the least work so far (ties to
// the lowest), a cascade's cell counting twice a baseline's (its phase 2 trains decoder and grasp
// network on top of the frozen encoder: about twice the step time, docs/accuracy.md §14). Every
// rank computes the same list.
std::vector<std::size_t> cell_ranks(const std::vector<CellPlace>& places, std::size_t rank_count) {
  std::vector<double> work(rank_count, 0.0);
  std::vector<std::size_t> owner;
  for (const CellPlace& place : places) {
    const std::size_t r =
        static_cast<std::size_t>(std::min_element(work.begin(), work.end()) - work.begin());
    work[r] += models::find_model(place.model)->has_pretraining() ? 2.0 : 1.0;
    owner.push_back(r);
  }
  return owner;
}

// Rank 0: every rank's cells, put back in sweep order (each rank's in its own sweep order).
std::vector<SweepCell> gather_cells(const std::vector<SweepCell>& mine,
                                    const std::vector<std::size_t>& owner,
                                    const Communicator& ranks) {
  json texts = json::array();
  for (const SweepCell& c : mine) texts.push_back(sweep_cell_json(c));
  const std::vector<std::string> gathered = ranks.gather_to_root(texts.dump());
  std::vector<SweepCell> cells;
  if (!ranks.is_root()) return cells;
  std::vector<json> per_rank;
  for (const std::string& text : gathered) per_rank.push_back(json::parse(text));
  std::vector<std::size_t> next(per_rank.size(), 0);
  for (const std::size_t r : owner)
    cells.push_back(
        parse_cell(per_rank[r].at(next[r]++).get<std::string>(), "rank " + std::to_string(r)));
  return cells;
}

// A phase 1's result.json, written once it ends: its wall time (from the checkpoint's history,
// so that a resumed phase 1 counts every epoch) and its options (null when written before they
// were recorded).
struct PretrainResult {
  double seconds = 0;
  json options;
};

PretrainResult read_pretrain_result(const fs::path& dir) {
  const fs::path path = dir / kCellResult;
  std::ifstream in(path);
  try {
    const json j = json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
    return {j.at("seconds").get<double>(), j.value("options", json())};
  } catch (const json::exception& e) {
    throw FileError(path.string(), std::string("not a phase-1 result: ") + e.what());
  }
}

void write_pretrain_result(const fs::path& dir, std::uint64_t seed, int fold, const json& options) {
  const fs::path vqvae = dir / kPretrainedCheckpoint;
  const models::CheckpointInfo info = models::read_checkpoint_info(vqvae);
  double seconds = 0;
  const auto history = info.extra.find("history");
  if (history != info.extra.end())
    for (const EpochRecord& r : history_from_json(history->second, vqvae.string()))
      seconds += r.seconds;
  write_text_atomically(
      dir / kCellResult,
      json{{"seed", seed}, {"fold", fold}, {"seconds", seconds}, {"options", options}}.dump() +
          "\n");
}
// ValueError when the snapshots or the scored checkpoint asked for cannot be had: a snapshot
// outside phase 2's epochs, or with a learning rate or an end that depends on the run's length
// (a snapshot must hold what a shorter run ends with), or a checkpoint no cell scores.
void check_scoring(const SweepOptions& options) {
  const TrainOptions& t = options.train;
  for (const int epoch : options.snapshot_epochs)
    if (epoch < 1 || epoch > t.grasp_epochs)
      throw ValueError("sweep: snapshot epoch " + std::to_string(epoch) +
                       " is outside phase 2's epochs 1-" + std::to_string(t.grasp_epochs));
  if (!options.snapshot_epochs.empty() &&
      (t.lr_schedule.to_string() != "constant" || t.patience > 0))
    throw ValueError("sweep: snapshots need a constant learning rate and no early stopping (not " +
                     t.lr_schedule.to_string() + ", patience " + std::to_string(t.patience) +
                     "), so that each holds what a run of its length ends with");
  const std::string& name = options.score_checkpoint;
  bool known = name == "best" || name == "last";
  for (const int epoch : options.snapshot_epochs) known = known || name == snapshot_name(epoch);
  if (!known)
    throw ValueError("sweep: no cell scores a checkpoint '" + name +
                     "' (best, last, or epochE for a snapshot asked for)");
}

// FileError naming `file` when the finished cell lacks a snapshot or the out-of-domain scores
// asked for now.
void check_cell_scoring(const SweepCell& cell, const SweepOptions& options,
                        const data::GraspDataset* out_of_domain, const fs::path& file) {
  const auto scored = [&](const std::string& name) {
    return (name == "best" && cell.scored_from == "best") ||
           std::any_of(cell.checkpoints.begin(), cell.checkpoints.end(),
                       [&](const CheckpointScores& k) { return k.name == name; });
  };
  for (const int epoch : options.snapshot_epochs)
    if (!scored(snapshot_name(epoch)))
      throw FileError(file.string(), "finished without the snapshot " + snapshot_name(epoch) +
                                         " asked for now; use another --out");
  if (!scored(options.score_checkpoint))
    throw FileError(file.string(), "finished without scoring its checkpoint '" +
                                       options.score_checkpoint + "'; use another --out");
  if (!out_of_domain) return;
  const std::string name = out_of_domain->root().lexically_normal().filename().string();
  bool same = cell.out_of_domain == name && !cell.checkpoints.empty();
  for (const CheckpointScores& k : cell.checkpoints) {
    same = same && k.out_of_domain.size() == out_of_domain->size();
    for (std::size_t i = 0; same && i < k.out_of_domain.size(); ++i)
      same = k.out_of_domain[i].id == data::image_id((*out_of_domain)[i]);
  }
  if (!same)
    throw FileError(file.string(),
                    "was not scored on the out-of-domain images of " + name + " asked for now (" +
                        (cell.out_of_domain.empty() ? "none" : "'" + cell.out_of_domain + "'") +
                        " there); use another --out");
}
}  // namespace

SweepResult run_sweep(const data::GraspDataset& dataset, const std::vector<data::Split>& folds,
                      const SweepOptions& options, const fs::path& out,
                      const SweepCallback& on_cell, const Communicator& ranks,
                      const data::GraspDataset* out_of_domain) {
  for (const std::string& name : options.models) {
    const models::ModelEntry* entry = models::find_model(name);
    if (!entry || !entry->is_grasp_model)
      throw ValueError("sweep: '" + name + "' is not a grasp model (" +
                       models::join_names(models::model_names(true)) + ")");
    for (const double r : options.ratios_of(name)) {
      if (!(r > 0 && r <= 1))
        throw ValueError("sweep: labelled ratio " + std::to_string(r) + " is not in (0, 1]");
      if (options.label_next && !(r > options.label_next->ratio))
        throw ValueError("sweep: labelled ratio " + ratio_text(r) + " does not exceed " +
                         ratio_text(options.label_next->ratio) +
                         ", the ratio of the cells whose networks choose the images to label "
                         "next");
    }
  }
  if (options.seeds < 1) throw ValueError("sweep: at least one seed");
  if (options.finished_only && ranks.size() > 1)
    throw ValueError("sweep: reading the finished cells alone needs one process, not " +
                     std::to_string(ranks.size()));
  check_scoring(options);
  if (folds.empty()) throw ValueError("sweep: no split to train and test on");
  for (const data::Split& fold : folds)
    if (fold.test.empty()) throw ValueError("sweep: a split has no test images");
  const json base_options =
      json::parse(options.train.model_options.empty() ? "{}" : options.train.model_options);
  const json vqvae_options = base_options.value("vqvae", json::object());
  const ConvPrecisionScope precision(options.train.precision);  // the cells' scoring too
  const auto rank = static_cast<std::size_t>(ranks.rank());
  const auto rank_count = static_cast<std::size_t>(ranks.size());
  const std::string who = ranks.size() > 1 ? "sweep rank " + std::to_string(rank) : "sweep";
  const bool cross_validation = folds.size() > 1;
  const auto fold_split = [&](int fold) -> const data::Split& {
    return folds[static_cast<std::size_t>(std::max(fold, 1) - 1)];
  };

  // The cells, and the phase 1 runs their cascades start from.
  std::vector<CellPlace> places;
  std::vector<PretrainPlace> pretrains;
  for (int s = 1; s <= options.seeds; ++s)
    for (int f = cross_validation ? 1 : 0; f <= (cross_validation ? int(folds.size()) : 0); ++f) {
      const auto seed = static_cast<std::uint64_t>(s);
      PretrainPlace pretrain{seed, f};
      for (const std::string& model : options.models)
        for (const double ratio : options.ratios_of(model)) {
          places.push_back({model, ratio, seed, f});
          if (models::find_model(model)->has_pretraining() &&
              !fs::exists(cell_folder(out, model, ratio, seed, f) / kCellResult))
            pretrain.needed = true;
        }
      pretrains.push_back(pretrain);
    }
  if (options.label_next) check_followed_cells(places, *options.label_next);
  fs::create_directories(out);

  // Finished runs whose result.json predates the recorded options, so were not checked.
  std::size_t unchecked = 0;

  // Phase 1 once per seed and fold, on every training image (phase 1 j on rank j % ranks), before
  // any cell: every cascade cell of the seed and fold starts from it.
  SweepResult result;
  for (std::size_t j = rank; j < pretrains.size(); j += rank_count) {
    const PretrainPlace& p = pretrains[j];
    const fs::path dir = pretrain_folder(out, p.seed, p.fold);
    if (!p.needed || options.finished_only) continue;
    TrainOptions o = options.train;
    o.model = "rggcnn2";
    o.model_options = json{{"vqvae", vqvae_options}}.dump();
    o.seed = p.seed;
    o.pretrain_only = true;
    const bool recorded = fs::exists(dir / kCellResult);
    if (recorded) {
      const json options_there = read_pretrain_result(dir).options;
      if (options_there.is_null())
        ++unchecked;
      else
        check_options(options_there, phase1_options(o), dir / kCellResult);
    }
    // A needed phase 1 whose VQ-VAE is gone (only its result.json kept) runs again.
    const bool train = !fs::exists(dir / kPretrainedCheckpoint);
    if (train) {
      // Each line in one write: the ranks share stderr, and a line written piecewise can have
      // another rank's line land inside it.
      std::cerr << who + ": phase 1 for seed " + std::to_string(p.seed) +
                       (p.fold > 0 ? " fold " + std::to_string(p.fold) : "") + " on " +
                       std::to_string(fold_split(p.fold).train.size()) + " training images\n";
      train_or_resume(dataset, fold_split(p.fold).train, o, dir, phase1_options);
    }
    if (train || !recorded) write_pretrain_result(dir, p.seed, p.fold, phase1_options(o));
  }
  ranks.barrier();
  for (const PretrainPlace& p : pretrains) {
    const fs::path dir = pretrain_folder(out, p.seed, p.fold);
    if (fs::exists(dir / kCellResult))
      result.pretrain.push_back({p.seed, p.fold, read_pretrain_result(dir).seconds});
  }

  // The cells, each on the rank cell_ranks gives it.
  const std::size_t total = places.size();
  const std::vector<std::size_t> owner = cell_ranks(places, rank_count);
  const auto mine = static_cast<std::size_t>(std::count(owner.begin(), owner.end(), rank));
  // This rank's finished cells, read back (and checked) first, so that the report written after
  // each cell holds every finished cell, not only those this run has reached.
  std::vector<std::optional<SweepCell>> known(total);
  const auto cell_options_of = [&](const CellPlace& place) {
    const fs::path vqvae = pretrain_folder(out, place.seed, place.fold) / kPretrainedCheckpoint;
    TrainOptions o =
        cell_options(options, base_options, place.model, place.ratio, place.seed, vqvae);
    if (options.label_next)
      o.labelled_first =
          labelled_next(dataset, fold_split(place.fold), o, *options.label_next, place.fold);
    return o;
  };
  std::size_t to_train = 0;
  for (std::size_t i = 0; i < total; ++i) {
    if (owner[i] != rank) continue;
    const CellPlace& place = places[i];
    const fs::path file =
        cell_folder(out, place.model, place.ratio, place.seed, place.fold) / kCellResult;
    if (!fs::exists(file)) {
      to_train += options.finished_only ? 0 : 1;
      continue;
    }
    SweepCell cell = read_cell(file);
    check_test_images(cell, dataset, fold_split(place.fold).test, file);
    if (cell.options.empty())
      ++unchecked;
    else
      check_options(json::parse(cell.options), deciding_options(cell_options_of(place)), file);
    check_cell_scoring(cell, options, out_of_domain, file);
    known[i] = scored_from(cell, options.score_checkpoint);
  }
  const auto known_cells = [&] {
    std::vector<SweepCell> cells;
    for (const std::optional<SweepCell>& c : known)
      if (c) cells.push_back(*c);
    return cells;
  };
  std::size_t done = 0, trained_here = 0;
  double trained_seconds = 0;
  for (std::size_t i = 0; i < total; ++i) {
    if (owner[i] != rank) continue;
    const CellPlace& place = places[i];
    const std::string name = place.model + " ratio " + ratio_text(place.ratio) + " seed " +
                             std::to_string(place.seed) +
                             (place.fold > 0 ? " fold " + std::to_string(place.fold) : "");
    if (!known[i]) {
      if (options.finished_only) continue;
      std::cerr << who + ": cell " + std::to_string(i + 1) + "/" + std::to_string(total) + ": " +
                       name + "\n";
      known[i] = train_cell({dataset, fold_split(place.fold), out_of_domain}, place.fold,
                            cell_options_of(place), options,
                            cell_folder(out, place.model, place.ratio, place.seed, place.fold));
      trained_seconds += known[i]->seconds;
      ++trained_here;
    }
    ++done;
    const auto eta = static_cast<int>(
        trained_here > 0 ? trained_seconds / static_cast<double>(trained_here) *
                               static_cast<double>(to_train - std::min(trained_here, to_train))
                         : 0);
    char line[240];
    std::snprintf(line, sizeof line,
                  "%s: %zu/%zu cells done; %s: %.1f%% on %zu test images; sweep ETA %d:%02d:%02d\n",
                  who.c_str(), done, mine, name.c_str(), 100 * known[i]->accuracy, known[i]->images,
                  eta / 3600, eta / 60 % 60, eta % 60);
    std::cerr << line;
    if (on_cell && rank_count == 1) {
      result.cells = known_cells();
      on_cell(result);
    }
  }
  result.cells = known_cells();
  if (unchecked > 0)
    std::cerr << who + ": " + std::to_string(unchecked) +
                     " finished runs were written before their options were recorded; their "
                     "options were not checked\n";
  if (options.finished_only && on_cell && rank_count == 1) on_cell(result);
  if (rank_count > 1) {
    result.cells = gather_cells(result.cells, owner, ranks);
    if (on_cell && ranks.is_root()) on_cell(result);
  }
  return result;
}

}  // namespace vqgrasp::train
