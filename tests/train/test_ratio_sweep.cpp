// The cross-validated ratio sweep on a small synthetic set: every image is a test image exactly
// once per cell, the pooled and paired figures add up from the per-image outcomes, phase 1 runs
// once per fold, a second run finds every cell done and trains nothing, and a finished run asked
// for with other options is refused. The image-wise protocol: shuffled folds, snapshots from one
// run that equal shorter runs, the last checkpoint's figures, the out-of-domain scores. Cells
// that label the images another sweep's networks are least sure of.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "small_run.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/detect/uncertainty.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/support/build_info.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/budget_curve.hpp"
#include "vqgrasp/train/ratio_sweep.hpp"
#include "vqgrasp/train/run_folder.hpp"
#include "vqgrasp/train/sweep_report.hpp"

namespace vqgrasp::train {
namespace fs = std::filesystem;

class CrossValidatedSweep : public OneThreadTest {};

TEST_F(CrossValidatedSweep, ScoresEveryImageOncePerCellAndPairsThem) {
  const data::GraspDataset& dataset = small_dataset();
  const std::vector<data::Split> folds = data::k_fold(dataset.size(), 2);
  SweepOptions options;
  options.models = {"ggcnn2", "rggcnn2"};
  options.ratios = {0.5};
  options.model_ratios["ggcnn2"] = {0.5, 1.0};
  options.train = small_options();
  options.train.grasp_epochs = 1;
  options.train.validation_share = 0.25;
  const fs::path out = testing::process_scratch_folder() / "cv_sweep";
  const SweepResult result = run_sweep(dataset, folds, options, out);

  // 2 folds x (ggcnn2 at 0.5 and 1, rggcnn2 at 0.5), in sweep order; phase 1 once per fold.
  ASSERT_EQ(result.cells.size(), 6u);
  EXPECT_EQ(result.cells[0].fold, 1);
  EXPECT_EQ(result.cells[5].fold, 2);
  EXPECT_EQ(result.cells[2].model, "rggcnn2");
  ASSERT_EQ(result.pretrain.size(), 2u);
  EXPECT_EQ(result.pretrain[1].fold, 2);
  EXPECT_TRUE(fs::exists(pretrain_folder(out, 1, 2) / "vqvae.safetensors"));
  EXPECT_TRUE(fs::exists(cell_folder(out, "ggcnn2", 1.0, 1, 2) / "result.json"));

  std::set<std::string> every_image;
  for (std::size_t i = 0; i < dataset.size(); ++i)
    every_image.insert(dataset[i].folder.empty() ? dataset[i].name
                                                 : dataset[i].folder + "/" + dataset[i].name);
  std::map<std::string, std::multiset<std::string>> scored;  // per model and ratio
  for (const SweepCell& c : result.cells) {
    EXPECT_EQ(c.per_image.size(), c.images);
    std::size_t successes = 0;
    for (const ImageOutcome& o : c.per_image) {
      scored[c.model + std::to_string(c.ratio)].insert(o.id);
      successes += o.success;
    }
    EXPECT_EQ(successes, c.successes);
    // Scored again with the best checkpoint's width calibration: the same images, in order.
    ASSERT_TRUE(c.calibrated.has_value());
    const CalibratedScores& k = *c.calibrated;
    EXPECT_GT(k.width_calibration, 0);
    ASSERT_EQ(k.per_image.size(), c.images);
    std::size_t calibrated_successes = 0;
    for (std::size_t i = 0; i < c.images; ++i) {
      EXPECT_EQ(k.per_image[i].id, c.per_image[i].id);
      calibrated_successes += k.per_image[i].success;
    }
    EXPECT_EQ(calibrated_successes, k.successes);
    EXPECT_DOUBLE_EQ(k.accuracy, static_cast<double>(k.successes) / static_cast<double>(c.images));
  }
  ASSERT_EQ(scored.size(), 3u);
  for (const auto& [cell, ids] : scored)
    EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()), every_image) << cell;
  for (const auto& [cell, ids] : scored) EXPECT_EQ(ids.size(), dataset.size()) << cell;

  const std::vector<PooledCell> pooled = pool_folds(result);
  ASSERT_EQ(pooled.size(), 3u);
  for (const PooledCell& p : pooled) {
    EXPECT_EQ(p.folds, 2u);
    EXPECT_EQ(p.images, dataset.size());
  }
  // The pair at 0.5, recounted from the per-image outcomes.
  const std::vector<PairedComparison> pairs = paired_comparisons(result);
  ASSERT_EQ(pairs.size(), 1u);
  const PairedComparison& pair = pairs[0];
  EXPECT_EQ(pair.cascade, "rggcnn2");
  EXPECT_EQ(pair.baseline, "ggcnn2");
  std::map<std::string, bool> baseline, cascade;
  for (const SweepCell& c : result.cells)
    if (c.ratio == 0.5)
      for (const ImageOutcome& o : c.per_image)
        (c.model == "ggcnn2" ? baseline : cascade)[o.id] = o.success;
  std::size_t only_cascade = 0, only_baseline = 0, both = 0, neither = 0;
  for (const auto& [id, success] : cascade) {
    only_cascade += success && !baseline.at(id);
    only_baseline += !success && baseline.at(id);
    both += success && baseline.at(id);
    neither += !success && !baseline.at(id);
  }
  EXPECT_EQ(pair.images, dataset.size());
  EXPECT_EQ(pair.both + pair.only_cascade + pair.only_baseline + pair.neither, pair.images);
  EXPECT_EQ(pair.only_cascade, only_cascade);
  EXPECT_EQ(pair.only_baseline, only_baseline);
  EXPECT_EQ(pair.both, both);
  EXPECT_EQ(pair.neither, neither);
  EXPECT_EQ(pair.p_value, grasp::mcnemar_exact_p(static_cast<int>(only_cascade),
                                                 static_cast<int>(only_baseline)));

  // Run again: every cell is read back, phase 1 is not needed, nothing is written anew.
  const fs::path checkpoint = pretrain_folder(out, 1, 1) / "vqvae.safetensors";
  fs::remove(checkpoint);  // a finished fold no longer needs its phase 1
  const auto written = fs::last_write_time(cell_folder(out, "rggcnn2", 0.5, 1, 1) / "result.json");
  const SweepResult again = run_sweep(dataset, folds, options, out);
  EXPECT_FALSE(fs::exists(checkpoint));
  EXPECT_EQ(fs::last_write_time(cell_folder(out, "rggcnn2", 0.5, 1, 1) / "result.json"), written);
  ASSERT_EQ(again.cells.size(), result.cells.size());
  for (std::size_t i = 0; i < again.cells.size(); ++i)
    EXPECT_EQ(sweep_cell_json(again.cells[i]), sweep_cell_json(result.cells[i]));
  ASSERT_EQ(again.pretrain.size(), 2u);
  EXPECT_EQ(again.pretrain[0].seconds, result.pretrain[0].seconds);

  // A cascade cell still to score whose fold's VQ-VAE is gone: phase 1 runs again, and the cell,
  // finished in its folder, is scored again to the same result.
  fs::remove(cell_folder(out, "rggcnn2", 0.5, 1, 1) / "result.json");
  const SweepResult rescored = run_sweep(dataset, folds, options, out);
  EXPECT_TRUE(fs::exists(checkpoint));
  ASSERT_EQ(rescored.cells.size(), result.cells.size());
  EXPECT_EQ(rescored.cells[2].successes, result.cells[2].successes);
  EXPECT_EQ(rescored.cells[2].grasp_epochs, result.cells[2].grasp_epochs);

  // Finished runs asked for with other options: an error naming the file and the option, never
  // a reuse; another worker count is the same run.
  const auto expect_refused = [&](const SweepOptions& other, const fs::path& file,
                                  const std::string& option) {
    try {
      run_sweep(dataset, folds, other, out);
      ADD_FAILURE() << "reused " << file << " with another " << option;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'" + option + "'"), std::string::npos) << e.what();
    }
  };
  SweepOptions more_epochs = options;
  more_epochs.train.grasp_epochs = 2;
  expect_refused(more_epochs, cell_folder(out, "ggcnn2", 0.5, 1, 1) / "result.json",
                 "grasp_epochs");
  // Nor are an fp32 sweep's cells read back as bf16 ones (a precision the options then record).
  SweepOptions bf16 = options;
  bf16.train.precision = ConvPrecision::bf16;
  expect_refused(bf16, cell_folder(out, "ggcnn2", 0.5, 1, 1) / "result.json", "precision");
  SweepOptions more_workers = options;
  more_workers.train.workers = options.train.workers + 1;
  EXPECT_EQ(run_sweep(dataset, folds, more_workers, out).cells.size(), result.cells.size());
  // Cells to score again from their folders' last checkpoints (every result.json removed, so no
  // finished cell is checked first), asked for with another patience: the first one's refused.
  for (const SweepCell& c : result.cells)
    fs::remove(cell_folder(out, c.model, c.ratio, c.seed, c.fold) / "result.json");
  SweepOptions patient = options;
  patient.train.patience = 3;
  expect_refused(patient, cell_folder(out, "ggcnn2", 0.5, 1, 1) / "last.safetensors", "patience");
  // A cascade cell still to train on a phase 1 run with fewer epochs than asked for now.
  fs::remove(cell_folder(out, "rggcnn2", 0.5, 1, 1) / "result.json");
  SweepOptions longer_phase1 = options;
  longer_phase1.train.pretrain_epochs = options.train.pretrain_epochs + 1;
  expect_refused(longer_phase1, pretrain_folder(out, 1, 1) / "result.json", "pretrain_epochs");
  EXPECT_EQ(run_sweep(dataset, folds, options, out).cells.size(), result.cells.size());
  // The report after the first cell holds every finished cell, not only those reached so far.
  fs::remove(cell_folder(out, "ggcnn2", 0.5, 1, 1) / "result.json");
  std::vector<std::size_t> reported;
  run_sweep(dataset, folds, options, out,
            [&](const SweepResult& so_far) { reported.push_back(so_far.cells.size()); });
  ASSERT_FALSE(reported.empty());
  EXPECT_EQ(reported.front(), result.cells.size());
  // Three folds into the folder of two: fold 1's test images are others.
  try {
    run_sweep(dataset, data::k_fold(dataset.size(), 3), options, out);
    ADD_FAILURE() << "read back cells of a 2-fold sweep as a 3-fold one";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("other test images"), std::string::npos) << e.what();
  }

  // The report: a pooled row per model, the paired row, the per-fold table.
  write_sweep_report(out, result, options, {"synthetic", "kfold:2", 8, 10, 2, std::nullopt});
  std::ifstream in(out / "table1.md");
  const std::string md(std::istreambuf_iterator<char>(in), {});
  EXPECT_NE(md.find("2-fold cross-validation"), std::string::npos) << md;
  EXPECT_NE(md.find("| rggcnn2 | ggcnn2 | 0.5 | 1 | 10 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Per fold"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(out / "table1.png"));
  // Every cell has calibrated scores, so the same report of them is written beside it.
  std::ifstream calibrated_in(out / "table1_calibrated.md");
  const std::string calibrated_md(std::istreambuf_iterator<char>(calibrated_in), {});
  EXPECT_NE(calibrated_md.find("the widths calibrated"), std::string::npos) << calibrated_md;
  EXPECT_NE(calibrated_md.find("| rggcnn2 | ggcnn2 | 0.5 | 1 | 10 |"), std::string::npos)
      << calibrated_md;
  EXPECT_TRUE(fs::exists(out / "table1_calibrated.json"));
  EXPECT_TRUE(fs::exists(out / "table1_calibrated.png"));
  // A bf16 sweep's report says so (an fp32 one says nothing of the precision).
  EXPECT_EQ(md.find("bf16"), std::string::npos) << md;
  write_sweep_report(out, result, bf16, {"synthetic", "kfold:2", 8, 10, 2, std::nullopt});
  std::ifstream bf16_in(out / "table1.md");
  const std::string bf16_md(std::istreambuf_iterator<char>(bf16_in), {});
  EXPECT_NE(bf16_md.find(", convolutions in bf16."), std::string::npos) << bf16_md;
}

TEST_F(CrossValidatedSweep, ImageWiseFoldsWithSnapshotsScoredOutOfDomain) {
  const data::GraspDataset& dataset = small_dataset();
  // Shuffled folds: every image tested once, the same for the same seed, not the contiguous ones.
  const std::vector<data::Split> folds = data::k_fold(dataset.size(), 2, 5);
  std::multiset<std::size_t> tested;
  for (const data::Split& f : folds) {
    tested.insert(f.test.begin(), f.test.end());
    EXPECT_EQ(f.train.size() + f.test.size(), dataset.size());
  }
  ASSERT_EQ(tested.size(), dataset.size());
  EXPECT_EQ(std::set<std::size_t>(tested.begin(), tested.end()).size(), dataset.size());
  EXPECT_EQ(data::k_fold(dataset.size(), 2, 5)[0].test, folds[0].test);
  EXPECT_NE(data::k_fold(dataset.size(), 2)[0].test, folds[0].test);

  const fs::path ood_dir = testing::process_scratch_folder() / "out_of_domain";
  data::write_synthetic_dataset(ood_dir, {11, 4});
  const data::GraspDataset out_of_domain(ood_dir);
  SweepOptions options;
  options.models = {"ggcnn2", "rggcnn2"};
  options.ratios = {0.5};
  options.train = small_options();
  options.train.grasp_epochs = 3;
  options.train.validation_share = 0.25;
  options.snapshot_epochs = {1, 2};
  options.score_checkpoint = "last";
  const fs::path out = testing::process_scratch_folder() / "image_wise_sweep";
  const SweepResult result =
      run_sweep(dataset, folds, options, out, {}, Communicator::self(), &out_of_domain);
  ASSERT_EQ(result.cells.size(), 4u);
  for (const SweepCell& c : result.cells) {
    EXPECT_EQ(c.scored_from, "last");
    EXPECT_EQ(c.out_of_domain, "out_of_domain");
    EXPECT_EQ(c.binary, build_info().commit);
    EXPECT_FALSE(c.calibrated.has_value());  // the best checkpoint's calibration
    ASSERT_EQ(c.checkpoints.size(), 4u);
    EXPECT_EQ(c.checkpoints[0].name, "best");
    EXPECT_EQ(c.checkpoints[1].name, "last");
    EXPECT_EQ(c.checkpoints[1].epoch, 3);
    EXPECT_EQ(c.checkpoints[2].name, "epoch1");
    EXPECT_EQ(c.checkpoints[3].name, "epoch2");
    // The figures are the last checkpoint's; every checkpoint scored every out-of-domain image.
    EXPECT_EQ(c.successes, c.checkpoints[1].successes);
    for (std::size_t i = 0; i < c.images; ++i)
      EXPECT_EQ(c.per_image[i].success, c.checkpoints[1].per_image[i].success);
    for (const CheckpointScores& k : c.checkpoints) {
      EXPECT_EQ(k.per_image.size(), c.images);
      ASSERT_EQ(k.out_of_domain.size(), out_of_domain.size());
      EXPECT_EQ(k.out_of_domain[0].id, out_of_domain[0].folder + "/" + out_of_domain[0].name);
    }
  }

  // A snapshot holds what a run of its length ends with, so its score is that run's: the fold-2
  // GGCNN2 cell's epoch-2 snapshot against the same cell trained for 2 epochs alone.
  const fs::path cell_dir = cell_folder(out, "ggcnn2", 0.5, 1, 2);
  TrainOptions shorter = options.train;
  shorter.model = "ggcnn2";
  shorter.labelled_ratio = 0.5;
  shorter.seed = 1;
  shorter.grasp_epochs = 2;
  RunOutput output;
  output.dir = testing::process_scratch_folder() / "two_epochs";
  train_two_phase(dataset, folds[1].train, shorter, output);
  const auto shorter_model = models::load_model(output.dir / kLastCheckpoint);
  const auto snapshot = models::load_model(snapshot_path(cell_dir, 2));
  EXPECT_EQ(values_of(*shorter_model), values_of(*snapshot));
  detect::DetectorOptions raw;
  raw.width_calibration = 1;
  const detect::GraspDetector detector(output.dir / kLastCheckpoint, raw);
  const detect::Evaluation e =
      detect::evaluate(dataset, folds[1].test, detect::detector_predictor(detector));
  const SweepCell& cell = result.cells[2];
  ASSERT_EQ(cell.model, "ggcnn2");
  ASSERT_EQ(cell.fold, 2);
  ASSERT_EQ(e.images.size(), cell.images);
  for (std::size_t i = 0; i < e.images.size(); ++i)
    EXPECT_EQ(e.images[i].score.success, cell.checkpoints[3].per_image[i].success);

  // Run again: nothing trains; read back with another checkpoint, its figures.
  const auto written = fs::last_write_time(cell_dir / "result.json");
  SweepOptions at_epoch1 = options;
  at_epoch1.score_checkpoint = "epoch1";
  const SweepResult again =
      run_sweep(dataset, folds, at_epoch1, out, {}, Communicator::self(), &out_of_domain);
  EXPECT_EQ(fs::last_write_time(cell_dir / "result.json"), written);
  ASSERT_EQ(again.cells.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(again.cells[i].scored_from, "epoch1");
    EXPECT_EQ(again.cells[i].successes, result.cells[i].checkpoints[2].successes);
  }
  // Asked for what the cells lack: another out-of-domain set, none, a snapshot not kept.
  const auto expect_refused = [&](const SweepOptions& o, const data::GraspDataset* ood,
                                  const std::string& words) {
    try {
      run_sweep(dataset, folds, o, out, {}, Communicator::self(), ood);
      ADD_FAILURE() << "read back cells that lack " << words;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("result.json"), std::string::npos) << e.what();
    }
  };
  expect_refused(options, &dataset, "out-of-domain images of small_dataset");
  SweepOptions third = options;
  third.snapshot_epochs = {1, 3};
  expect_refused(third, &out_of_domain, "snapshot epoch3");
  // The contiguous folds' test images are others.
  try {
    run_sweep(dataset, data::k_fold(dataset.size(), 2), options, out, {}, Communicator::self(),
              &out_of_domain);
    ADD_FAILURE() << "read back shuffled folds' cells as contiguous ones";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("fold assignment"), std::string::npos) << e.what();
  }
  // Snapshots that cannot hold a shorter run's weights, or a checkpoint no cell scores.
  for (const auto& change : std::vector<std::function<void(SweepOptions&)>>{
           [](SweepOptions& o) { o.train.patience = 2; },
           [](SweepOptions& o) { o.train.lr_schedule = LrSchedule::parse("cosine"); },
           [](SweepOptions& o) { o.snapshot_epochs = {0}; },
           [](SweepOptions& o) { o.snapshot_epochs = {4}; },
           [](SweepOptions& o) { o.score_checkpoint = "epoch3"; }}) {
    SweepOptions bad = options;
    change(bad);
    EXPECT_THROW(run_sweep(dataset, folds, bad, out), ValueError);
  }

  // The out-of-domain view and the budget curve, pooled over both folds.
  const SweepResult view = out_of_domain_view(result);
  ASSERT_EQ(view.cells.size(), 4u);
  EXPECT_EQ(view.cells[0].images, out_of_domain.size());
  EXPECT_EQ(view.cells[0].successes, result.cells[0].checkpoints[1].out_of_domain_successes);
  const std::vector<BudgetCurve> curves = budget_curves(result);
  ASSERT_EQ(curves.size(), 2u);
  for (const BudgetCurve& c : curves) {
    EXPECT_EQ(c.folds, 2u);
    ASSERT_EQ(c.snapshots.size(), 2u);
    EXPECT_EQ(c.snapshots[1].epoch, 2);
    std::size_t successes = 0;
    for (const SweepCell& cell : result.cells)
      if (cell.model == c.model) successes += cell.checkpoints[3].successes;
    EXPECT_EQ(c.snapshots[1].successes, successes);
    EXPECT_EQ(c.snapshots[1].images, dataset.size());
    EXPECT_EQ(c.snapshots[1].out_of_domain_images, 2 * out_of_domain.size());
    // The pairing with the snapshot before accounts for the change in successes.
    const PairCounts& gain = c.snapshots[1].gain;
    EXPECT_EQ(gain.images, dataset.size());
    EXPECT_EQ(static_cast<long>(c.snapshots[1].successes) - static_cast<long>(gain.only_first),
              static_cast<long>(c.snapshots[0].successes) - static_cast<long>(gain.only_second));
    EXPECT_EQ(c.best_against_last.images, dataset.size());
  }
  write_sweep_report(out, result, options, {"synthetic", "kfold:2:5", 5, 10, 2, 5});
  std::ifstream md_in(out / "table1.md");
  const std::string md(std::istreambuf_iterator<char>(md_in), {});
  EXPECT_NE(md.find("shuffled with seed 5"), std::string::npos) << md;
  EXPECT_NE(md.find("last checkpoint"), std::string::npos) << md;
  std::ifstream ood_in(out / "table1_out_of_domain.md");
  const std::string ood(std::istreambuf_iterator<char>(ood_in), {});
  EXPECT_NE(ood.find("all 4 images of `out_of_domain`"), std::string::npos) << ood;
  std::ifstream budget_in(out / "budget.md");
  const std::string budget(std::istreambuf_iterator<char>(budget_in), {});
  EXPECT_NE(budget.find("## rggcnn2, labelled ratio 0.5, seed 1 (2 folds"), std::string::npos)
      << budget;
  EXPECT_TRUE(fs::exists(out / "budget.png"));
  EXPECT_FALSE(fs::exists(out / "table1_calibrated.md"));
}

// Labelling by uncertainty (the labelling tool's order, measured as Table-1 cells): each cell
// labels the images of another sweep's cell at a lower ratio, then those that cell's last
// checkpoint is least sure of (the lowest Q peaks first), recorded in its options; a second run
// finds the cells done; a ratio that does not exceed the other one, or a cell to follow that has
// not finished, is refused.
TEST_F(CrossValidatedSweep, LabelsNextTheImagesAnotherCellsNetworkIsLeastSureOf) {
  const data::GraspDataset& dataset = small_dataset();
  const std::vector<data::Split> folds = data::k_fold(dataset.size(), 2, 5);
  SweepOptions first;
  first.models = {"ggcnn2"};
  first.ratios = {0.2};
  first.train = small_options();
  first.train.grasp_epochs = 1;
  first.train.validation_share = 0.25;
  first.score_checkpoint = "last";
  const fs::path before = testing::process_scratch_folder() / "label_next_before";
  run_sweep(dataset, folds, first, before);
  SweepOptions next = first;
  next.ratios = {0.6};
  next.label_next = SweepOptions::LabelNext{before, 0.2};
  const fs::path out = testing::process_scratch_folder() / "label_next";
  const SweepResult result = run_sweep(dataset, folds, next, out);
  ASSERT_EQ(result.cells.size(), 2u);
  for (const SweepCell& c : result.cells) {
    TrainOptions followed = first.train;
    followed.model = "ggcnn2";
    followed.labelled_ratio = 0.2;
    followed.seed = 1;
    const std::vector<std::size_t>& train = folds[static_cast<std::size_t>(c.fold - 1)].train;
    const RunImages images = run_images(dataset, train, followed);
    ASSERT_EQ(images.partition.labelled.size(), 1u);
    const detect::GraspDetector detector(cell_folder(before, "ggcnn2", 0.2, 1, c.fold) /
                                         kLastCheckpoint);
    // The labelled images of the cell followed, then the others by their Q peaks, lowest first.
    const auto recorded =
        nlohmann::json::parse(c.options).at("labelled_first").get<std::vector<std::string>>();
    ASSERT_EQ(recorded.size(), images.training.size());
    EXPECT_EQ(recorded[0], data::image_id(dataset[images.partition.labelled[0]]));
    std::map<std::string, double> peak;
    for (const std::size_t i : images.partition.unlabelled)
      peak[data::image_id(dataset[i])] =
          detect::quality_peak(detector.detect(data::load_image(dataset[i])));
    ASSERT_EQ(peak.size(), recorded.size() - 1);
    for (std::size_t k = 1; k < recorded.size(); ++k) {
      ASSERT_EQ(peak.count(recorded[k]), 1u) << recorded[k];
      if (k > 1) {
        EXPECT_LE(peak[recorded[k - 1]], peak[recorded[k]]) << k;
      }
    }
    // The cell labelled the first n1 of them.
    TrainOptions own = followed;
    own.labelled_ratio = 0.6;
    own.labelled_first = recorded;
    const data::Partition p = run_images(dataset, train, own).partition;
    EXPECT_EQ(c.labelled_images, p.labelled.size());
    std::set<std::string> labelled,
        wanted(recorded.begin(), recorded.begin() + static_cast<std::ptrdiff_t>(p.labelled.size()));
    for (const std::size_t i : p.labelled) labelled.insert(data::image_id(dataset[i]));
    EXPECT_EQ(labelled, wanted);
  }
  const auto written = fs::last_write_time(cell_folder(out, "ggcnn2", 0.6, 1, 1) / "result.json");
  EXPECT_EQ(run_sweep(dataset, folds, next, out).cells.size(), 2u);
  EXPECT_EQ(fs::last_write_time(cell_folder(out, "ggcnn2", 0.6, 1, 1) / "result.json"), written);
  write_sweep_report(out, result, next, {"synthetic", "kfold:2:5", 8, 10, 2, std::nullopt});
  std::ifstream in(out / "table1.md");
  const std::string md(std::istreambuf_iterator<char>(in), {});
  EXPECT_NE(md.find("then those that cell's last checkpoint is least sure of"), std::string::npos)
      << md;

  SweepOptions lower = next;
  lower.ratios = {0.2};
  try {
    run_sweep(dataset, folds, lower, testing::process_scratch_folder() / "label_next_lower");
    ADD_FAILURE() << "labelled next at a ratio that does not exceed the followed cells'";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("labelled ratio 0.2 does not exceed 0.2"),
              std::string::npos)
        << e.what();
  }
  SweepOptions unfinished = next;
  unfinished.label_next->sweep = testing::process_scratch_folder() / "no_such_sweep";
  try {
    run_sweep(dataset, folds, unfinished, testing::process_scratch_folder() / "label_next_none");
    ADD_FAILURE() << "followed a cell that does not exist";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_sweep"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has not finished"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(testing::process_scratch_folder() / "label_next_none"));
}

TEST_F(CrossValidatedSweep, ACellMissingAFoldIsMarkedIncomplete) {
  SweepResult result;
  SweepCell c;
  c.model = "ggcnn2";
  c.ratio = 0.3;
  c.seed = 1;
  c.fold = 1;
  c.images = 4;
  c.successes = 3;
  c.accuracy = 0.75;
  c.per_image = {{"a", true}, {"b", true}, {"c", true}, {"d", false}};
  result.cells.push_back(c);
  const std::vector<SweepSummary> summary = summarise_sweep(result, 2);
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_FALSE(summary[0].complete);
  EXPECT_DOUBLE_EQ(summary[0].mean, 75.0);
  c.fold = 2;
  c.successes = 1;
  c.accuracy = 0.25;
  result.cells.push_back(c);
  const std::vector<PooledCell> pooled = pool_folds(result);
  ASSERT_EQ(pooled.size(), 1u);
  EXPECT_EQ(pooled[0].images, 8u);
  EXPECT_EQ(pooled[0].successes, 4u);
  EXPECT_DOUBLE_EQ(pooled[0].fold_mean, 50.0);
  EXPECT_NEAR(pooled[0].fold_sd, std::sqrt(2 * 25.0 * 25.0), 1e-9);
  EXPECT_TRUE(summarise_sweep(result, 2)[0].complete);
}

}  // namespace vqgrasp::train
