// The ratio sweep's report, the paper's Table 1 beside the measured one: table1.md (per model and
// ratio the accuracy pooled over every fold's test images with its Wilson 95 % interval, or mean
// ± sd over seeds, the per-fold mean and spread, the paper's figure beside each cell; the paired
// comparison of each cascade with its own grasp network on the same images, with McNemar's exact
// p; wall time per cell), table1.json (every cell and the summaries) and table1.png (accuracy
// against the labelled ratio, one line per model with error bars, the paper's points as markers).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "vqgrasp/train/ratio_sweep.hpp"

namespace vqgrasp::train {

/// The accuracy (%) the paper reports for `model` at `ratio`, where it gives one: RGGCNN2 at
/// 0.1, 0.3, 0.5, 0.7 and 0.9; GGCNN (every label) at 1.0.
std::optional<double> paper_accuracy(const std::string& model, double ratio);

/// What the report says about where the numbers come from.
struct SweepContext {
  std::string data;   ///< the dataset folder
  std::string split;  ///< "image", "object", "kfold:K:I", or "kfold:K" for a cross-validation
  std::size_t train_images = 0, test_images = 0;  ///< per fold, and over all folds
  int folds = 1;                                  ///< 1 for one split
  /// A cross-validation's folds of images shuffled with this seed (image-wise); none: contiguous.
  std::optional<std::uint64_t> fold_seed;
};

/// A model at a ratio and a seed, over the folds that have finished.
struct PooledCell {
  std::string model;
  double ratio = 0;
  std::uint64_t seed = 0;
  std::size_t folds = 0;  ///< folds finished
  std::size_t images = 0, successes = 0;
  double accuracy = 0, ci_low = 0, ci_high = 1;  ///< pooled over the folds' test images
  double fold_mean = 0, fold_sd = 0;             ///< of the per-fold accuracies (sd 0 for one fold)
  double seconds = 0;
};
std::vector<PooledCell> pool_folds(const SweepResult& result);

/// Mean and sample standard deviation (0 for one seed) of a model's pooled accuracy at a ratio
/// (%), over the seeds whose every fold has finished (`seeds` of them; `complete` false when
/// some seed still lacks a fold).
struct SweepSummary {
  std::string model;
  double ratio = 0;
  std::size_t seeds = 0;
  double mean = 0, sd = 0;
  bool complete = true;
};
std::vector<SweepSummary> summarise_sweep(const SweepResult& result, int folds = 1);

/// A cascade against its own grasp network (rggcnn2 with ggcnn2, rggcnn with ggcnn) at one ratio
/// and seed, on the test images both have scored.
struct PairedComparison {
  std::string cascade, baseline;
  double ratio = 0;
  std::uint64_t seed = 0;
  std::size_t images = 0, both = 0, only_cascade = 0, only_baseline = 0, neither = 0;
  double p_value = 1;  ///< McNemar's exact test
};
/// ValueError when the two models' cells of a fold scored different images.
std::vector<PairedComparison> paired_comparisons(const SweepResult& result);

/// Writes table1.md, table1.json and table1.png into `out` (atomically; FileError naming the
/// file when one cannot be written); when every cell has calibrated scores, also
/// table1_calibrated.md, .json and .png: the same report of those; when cells were scored out of
/// domain, table1_out_of_domain.md, .json and .png of those scores; when they kept snapshots,
/// budget.md and .png (budget_curve.hpp).
void write_sweep_report(const std::filesystem::path& out, const SweepResult& result,
                        const SweepOptions& options, const SweepContext& context);

}  // namespace vqgrasp::train
