// The budget curve of a sweep whose cells kept snapshots: per model, ratio and seed, the accuracy
// after each snapshot's number of training steps, pooled over the folds that scored it, on the
// test images and on the out-of-domain images, each snapshot paired image by image with the one
// before it (McNemar's exact p: does the longer run gain more than the noise?), and the best-on-
// validation checkpoint paired with the last one. budget.md and budget.png; read it, never select
// by it per cell: a budget is one number for every model.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vqgrasp/train/ratio_sweep.hpp"
#include "vqgrasp/train/sweep_comparison.hpp"

namespace vqgrasp::train {

/// One checkpoint of a model at a ratio and seed, pooled over the folds that scored it.
struct BudgetPoint {
  std::string checkpoint;  ///< snapshot_name(E), "best" or "last"
  int epoch = 0;           ///< a snapshot's epoch (0 for best and last)
  std::size_t folds = 0;
  std::size_t images = 0, successes = 0;
  std::size_t out_of_domain_images = 0, out_of_domain_successes = 0;
  /// Against the snapshot before (none for the first): only_first, the images only this one gets.
  PairCounts gain, out_of_domain_gain;
};

struct BudgetCurve {
  std::string model;
  double ratio = 0;
  std::uint64_t seed = 0;
  std::size_t folds = 0;               ///< folds finished
  std::size_t labelled_images = 0;     ///< summed over them
  std::vector<BudgetPoint> snapshots;  ///< in epoch order
  /// only_first: the images only the best-on-validation checkpoint gets, against the last one.
  PairCounts best_against_last, out_of_domain_best_against_last;
};

/// The curves of the cells that scored snapshots, in sweep order (model, ratio, seed), over the
/// folds finished. ValueError when two folds' cells of one curve scored different snapshots.
std::vector<BudgetCurve> budget_curves(const SweepResult& result);

/// Writes budget.md and budget.png into `out` (atomically): each curve's points with the steps
/// (epochs x batches per epoch) and passes over the labelled images they stand for, pooled
/// accuracies with Wilson intervals, and the paired rows. Nothing when no cell kept snapshots.
void write_budget_report(const std::filesystem::path& out, const SweepResult& result,
                         const SweepOptions& options);

}  // namespace vqgrasp::train
