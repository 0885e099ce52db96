// The paper's Table 1 protocol: models x labelled ratios x seeds on one split of one dataset, or
// on every fold of a cross-validation (each image a test image exactly once per cell). Per seed
// and fold, phase 1 runs once on every training image (labels unused) and its VQ-VAE is reused by
// every cascade at every ratio; each cell trains phase 2 on its labelled share and is scored on
// the fold's test images (and, when given, on every image of an out-of-domain set), from its
// best-on-validation and last checkpoints and from snapshots taken at given epochs of the same
// run, with evaluate_iou's detector and metric (top-1, exact IoU), keeping every image's outcome
// for paired tests; one of those checkpoints gives the cell's figures. Every run has
// its own folder under the sweep's, so an interrupted sweep resumes: finished cells are read
// back (from their result.json alone), a cell or phase 1 cut off mid-way is resumed from its last
// checkpoint, and a phase 1 whose cells are all finished is not needed again. Each result.json
// records the options its run was trained with; a finished run asked for with other options is an
// error naming the file and the first option that differs, never a silent reuse.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

struct SweepOptions {
  std::vector<std::string> models = {"ggcnn2", "rggcnn", "rggcnn2"};
  std::vector<double> ratios = {0.1, 0.3, 0.5, 0.7, 0.9};
  /// Per model, the ratios it runs at instead of `ratios` (GGCNN at 1.0 alone, say).
  std::map<std::string, std::vector<double>> model_ratios;
  int seeds = 1;  ///< seeds 1..seeds
  /// Train nothing: read back the finished cells (and phase 1 runs) alone, so that the report of
  /// a study still under way can be written.
  bool finished_only = false;
  /// Everything else a run takes (epochs, batches, sizes, augmentation, learning rates); its
  /// model, ratio, seed, pretrained and pretrain_only are set per run. Its model_options'
  /// "vqvae" object (if any) configures the shared VQ-VAE.
  TrainOptions train;
  /// Phase-2 epochs after which each cell keeps a snapshot of its weights and scores it: at a
  /// constant learning rate and without early stopping (ValueError otherwise), a snapshot holds
  /// the weights a run of that many epochs ends with, so one long run gives a budget curve.
  std::vector<int> snapshot_epochs;
  /// The checkpoint that gives a cell's figures: "best" (best on validation), "last", or a
  /// snapshot's snapshot_name(E). A finished cell read back with another choice gives that
  /// checkpoint's figures, when it scored it.
  std::string score_checkpoint = "best";
  /// Where a cell's labels go: by default the seeded order of its training images (nested: a
  /// cell's labelled images hold those of the same cell at a lower ratio). With label_next, each
  /// cell labels the labelled images of the cell at `ratio` in the sweep folder `sweep` (the same
  /// model, seed and fold, finished, trained with these options), then the others of its
  /// training images that cell's last checkpoint is least sure of (detect/uncertainty.hpp):
  /// the uncertainty order of the labelling tool, against the plain sweep's random one. Every
  /// ratio of the sweep must exceed `ratio`.
  struct LabelNext {
    std::filesystem::path sweep;
    double ratio = 0;
  };
  std::optional<LabelNext> label_next;

  /// The ratios `model` runs at: its model_ratios entry, else `ratios`.
  const std::vector<double>& ratios_of(const std::string& model) const;
};

/// One test image's outcome in a cell.
struct ImageOutcome {
  std::string id;  ///< "<folder>/<sample name>" ("10/pcd1005"), or the name without a folder
  bool success = false;
};

/// A cell's test images scored again with the width calibration its best checkpoint stores.
struct CalibratedScores {
  double width_calibration = 1;  ///< 1 when the checkpoint stores none
  double accuracy = 0, ci_low = 0, ci_high = 0;
  std::size_t successes = 0;
  std::vector<ImageOutcome> per_image;  ///< in test order
};

/// One checkpoint of a cell, scored with the widths raw: on the fold's test images and on every
/// image of the out-of-domain set (none without one).
struct CheckpointScores {
  std::string name;  ///< "best", "last" or snapshot_name(E)
  int epoch = 0;     ///< the phase-2 epoch it holds
  std::size_t successes = 0;
  std::vector<ImageOutcome> per_image;  ///< in test order
  std::size_t out_of_domain_successes = 0;
  std::vector<ImageOutcome> out_of_domain;  ///< in the set's order
};

/// "epoch<E>": the name of the snapshot after phase-2 epoch E.
std::string snapshot_name(int epoch);

/// One finished cell: a model at a ratio, a seed and a fold.
struct SweepCell {
  std::string model;
  double ratio = 0;
  std::uint64_t seed = 0;
  int fold = 0;  ///< 0: the sweep's one split; 1..K: the cross-validation fold tested
  double accuracy = 0, ci_low = 0, ci_high = 0;  ///< on the fold's test images
  std::size_t images = 0, successes = 0;
  std::size_t labelled_images = 0;
  double best_val_accuracy = -1;  ///< -1 without validation
  int grasp_epochs = 0;           ///< phase-2 epochs run (fewer than asked when stopped early)
  double seconds = 0;             ///< phase 2's epochs and scoring (phase 1 is the fold's, shared)
  std::vector<ImageOutcome> per_image;  ///< in test order, the widths uncalibrated
  /// The same images with the widths calibrated; none in cells written before it was recorded.
  std::optional<CalibratedScores> calibrated;
  /// The options it was trained with (compact JSON of every TrainOptions field but the worker
  /// count and the VQ-VAE's path); empty for a cell written before they were recorded.
  std::string options;
  /// The checkpoint the figures above come from ("best" in cells written before it was recorded).
  std::string scored_from = "best";
  /// Every checkpoint scored (none in cells written before they were recorded).
  std::vector<CheckpointScores> checkpoints;
  /// The out-of-domain set its checkpoints were scored on: the folder's name ("" for none).
  std::string out_of_domain;
  /// The commit of the binary that finished it (BuildInfo::commit; "" in older cells).
  std::string binary;
};

/// `cell` with the figures of its checkpoint `name` (its calibrated scores kept only for "best",
/// the checkpoint whose calibration they used). ValueError naming the cell when it did not score
/// that checkpoint.
SweepCell scored_from(const SweepCell& cell, const std::string& name);

/// {"model", "ratio", "seed", "fold", "accuracy", "ci95": [low, high], "images", "successes",
///  "labelled_images", "best_val_accuracy", "grasp_epochs", "seconds",
///  "per_image": [{"id", "success"}], "calibrated": {"width_calibration", "accuracy", "ci95",
///  "successes", "per_image"}, "options": {...}, "scored_from", "out_of_domain", "binary",
///  "checkpoints": [{"name", "epoch", "successes", "per_image", "out_of_domain_successes",
///  "out_of_domain_per_image"}]}, compact ("calibrated", "options", "checkpoints",
///  "out_of_domain" and "binary" only when known).
std::string sweep_cell_json(const SweepCell& cell);

/// One phase 1 of the sweep (a seed's and a fold's).
struct PretrainRun {
  std::uint64_t seed = 0;
  int fold = 0;
  double seconds = 0;  ///< its wall time (recorded in its folder's result.json)
};

struct SweepResult {
  std::vector<SweepCell> cells;       ///< in sweep order: seed, fold, model, ratio
  std::vector<PretrainRun> pretrain;  ///< the phase 1 runs that exist, in sweep order
};

/// The cells scored on the out-of-domain set instead of their test images (per_image and the
/// figures of their scored_from checkpoint there; no calibrated scores), for the same report;
/// cells without out-of-domain scores are left out.
SweepResult out_of_domain_view(const SweepResult& result);

/// Whether two labelled ratios name the same cell (equal to 1e-9).
bool same_ratio(double a, double b);

/// The folder of a cell ("<model>-ratio<r>-seed<s>", with "-fold<f>" in a cross-validation) and
/// of a phase 1 ("pretrain-seed<s>", "pretrain-seed<s>-fold<f>").
std::filesystem::path cell_folder(const std::filesystem::path& out, const std::string& model,
                                  double ratio, std::uint64_t seed, int fold = 0);
std::filesystem::path pretrain_folder(const std::filesystem::path& out, std::uint64_t seed,
                                      int fold = 0);

/// The finished cells of a sweep folder, read back from each cell folder's result.json (the
/// phase-1 folders skipped), in sweep order: seed, fold, model, ratio. FileError naming `dir`
/// when it is not a folder or holds no finished cell, or naming a result.json that is not a cell
/// result or lies in another cell's folder.
SweepResult read_sweep_folder(const std::filesystem::path& dir);

/// Called after each finished cell (read back or trained) with the result so far; over several
/// ranks, once on the root with every rank's cells.
using SweepCallback = std::function<void(const SweepResult&)>;

/// Runs (or resumes) the sweep into `out`: on `folds[0]` alone when there is one split (fold 0),
/// else on each fold f = 1..K of the cross-validation `folds` (trained on folds[f - 1].train,
/// scored on its test part). ValueError for an unknown model, a ratio outside (0, 1], fewer than
/// one seed, no folds or a fold without test images.
/// Over several `ranks` (every rank calls it alike, `out` on a file system they share), each run
/// is one rank's alone: phase 1 j (in sweep order: seed, fold) on rank j % ranks, all of them
/// before any cell, then each cell (in sweep order) on the rank with the least work so far, a
/// cascade's cell counting twice a baseline's. The root gathers every cell and returns the whole
/// result; another rank returns its own cells (and the phase-1 runs). FileError naming the
/// result.json when a finished cell or phase 1 was trained with other options than asked, or a
/// finished cell lacks a snapshot or the out-of-domain scores asked for.
/// With `out_of_domain`, every checkpoint of a cell is also scored on all of its images.
SweepResult run_sweep(const data::GraspDataset& dataset, const std::vector<data::Split>& folds,
                      const SweepOptions& options, const std::filesystem::path& out,
                      const SweepCallback& on_cell = {},
                      const Communicator& ranks = Communicator::self(),
                      const data::GraspDataset* out_of_domain = nullptr);

}  // namespace vqgrasp::train
