// The paper's Table 1 protocol: models x labelled ratios x seeds on one split of one dataset.
// Per seed, phase 1 runs once on every training image (labels unused) and its VQ-VAE is reused by
// every cascade at every ratio; each cell trains phase 2 on its labelled share and is scored on
// the split's test images, from its best-on-validation checkpoint, with evaluate_iou's detector
// and metric (top-1, exact IoU). Every run has its own folder under the sweep's, so an
// interrupted sweep resumes: finished cells are read back, a cell or phase 1 cut off mid-way is
// resumed from its last checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

struct SweepOptions {
  std::vector<std::string> models = {"ggcnn2", "rggcnn", "rggcnn2"};
  std::vector<double> ratios = {0.1, 0.3, 0.5, 0.7, 0.9};
  int seeds = 1;  ///< seeds 1..seeds
  /// Everything else a run takes (epochs, batches, sizes, augmentation, learning rates); its
  /// model, ratio, seed, pretrained and pretrain_only are set per run. Its model_options'
  /// "vqvae" object (if any) configures the shared VQ-VAE.
  TrainOptions train;
};

/// One finished cell.
struct SweepCell {
  std::string model;
  double ratio = 0;
  std::uint64_t seed = 0;
  double accuracy = 0, ci_low = 0, ci_high = 0;  ///< on the test images
  std::size_t images = 0, successes = 0;
  std::size_t labelled_images = 0;
  double best_val_accuracy = -1;  ///< -1 without validation
  double seconds = 0;             ///< phase 2 and scoring (phase 1 is the seed's, shared)
};

/// {"model", "ratio", "seed", "accuracy", "ci95": [low, high], "images", "successes",
///  "labelled_images", "best_val_accuracy", "seconds"}, compact.
std::string sweep_cell_json(const SweepCell& cell);

struct SweepResult {
  std::vector<SweepCell> cells;  ///< in sweep order: seed, model, ratio
  /// Per seed: phase 1's wall time (from its checkpoint's history, also when read back).
  std::vector<std::pair<std::uint64_t, double>> pretrain_seconds;
};

/// The folder of a cell ("<model>-ratio<r>-seed<s>") and of a seed's phase 1 ("pretrain-seed<s>").
std::filesystem::path cell_folder(const std::filesystem::path& out, const std::string& model,
                                  double ratio, std::uint64_t seed);
std::filesystem::path pretrain_folder(const std::filesystem::path& out, std::uint64_t seed);

/// Called after each finished cell (read back or trained) with the result so far; over several
/// ranks, once on the root with every rank's cells.
using SweepCallback = std::function<void(const SweepResult&)>;

/// Runs (or resumes) the sweep into `out`. ValueError for an unknown model, a ratio outside
/// (0, 1], fewer than one seed, or no test images.
/// Over several `ranks` (every rank calls it alike, `out` on a file system they share), each run
/// is one rank's alone: seed s's phase 1 on rank (s - 1) % ranks, all of them before any cell,
/// then cell i (in sweep order) on rank i % ranks. The root gathers every cell and returns the
/// whole result; another rank returns its own cells (and the phase-1 times).
SweepResult run_sweep(const data::GraspDataset& dataset, const data::Split& split,
                      const SweepOptions& options, const std::filesystem::path& out,
                      const SweepCallback& on_cell = {},
                      const Communicator& ranks = Communicator::self());

}  // namespace vqgrasp::train
