// The files of a training run in its folder, written after every epoch so that a run can be
// watched, stopped and resumed: last.safetensors (the model with the optimiser's state and what
// resuming needs: the training options, the history, the codebook's restart state),
// best.safetensors (the phase-2 epoch with the highest validation accuracy, ties to the later
// epoch; every phase-2 epoch when there is no validation), vqvae.safetensors (phase 1's VQ-VAE, for
// TrainOptions::pretrained), snapshot-epoch<E>.safetensors (the weights after phase-2 epoch E, when
// RunOutput asks for it), history.json and loss.png. Every checkpoint carries the
// preprocessing (data/preprocessing.hpp) and is written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/vqvae.hpp"
#include "vqgrasp/optim/optimizer.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

inline constexpr const char* kLastCheckpoint = "last.safetensors";
inline constexpr const char* kBestCheckpoint = "best.safetensors";
inline constexpr const char* kPretrainedCheckpoint = "vqvae.safetensors";
inline constexpr const char* kHistoryFile = "history.json";
inline constexpr const char* kLossChart = "loss.png";

/// What a run folder's last.safetensors says about its run.
struct RunRecord {
  TrainOptions options;
  models::CheckpointInfo info;  ///< its metadata: phase, epoch, split, held-out ids, ...
};

/// The snapshot of the weights after phase-2 epoch `epoch`: dir/snapshot-epoch<E>.safetensors.
std::filesystem::path snapshot_path(const std::filesystem::path& dir, int epoch);

/// FileError naming the file when `dir` holds no last.safetensors written by a training run.
RunRecord read_run(const std::filesystem::path& dir);

/// The data a run trains on, as its checkpoints record it (metadata "split"), so that a resumed
/// run opens the same folder alike and evaluate_iou knows where its held-out images come from.
struct RunData {
  std::filesystem::path data;              ///< the dataset folder
  std::string spec;                        ///< the split (data/split_spec.hpp)
  std::string dataset;                     ///< "cornell" or "jacquard" ("": detected)
  std::string jacquard_depth = "perfect";  ///< Jacquard's depth image: "perfect" or "stereo"
};

/// {"spec", "data" (made absolute), "dataset", "jacquard_depth"}, compact: a run's
/// RunOutput::info.split.
std::string run_data_json(const RunData& data);

/// The RunData of a run_data_json text (a run's metadata "split"). FileError naming `file` when
/// it names no data folder and split.
RunData run_data_from_json(const std::string& text, const std::string& file);

/// A stamp of the training images (their count and ids) and of the images without labels that
/// phase 1 reads besides (none: the stamp of the training images alone), stored to check that a
/// resumed run trains on the same images.
std::string training_images_stamp(const data::GraspDataset& dataset,
                                  const std::vector<std::size_t>& train,
                                  const std::vector<data::Sample>& unlabelled = {});

class RunFolder {
 public:
  /// Creates output.dir. `train_stamp` is training_images_stamp of the run's images.
  RunFolder(const RunOutput& output, const TrainOptions& options, const std::string& train_stamp);

  /// After the epoch history.back(): best.safetensors when it is the best phase-2 epoch so far,
  /// its snapshot when RunOutput::snapshot_epochs names it, then last.safetensors (with
  /// `optimizer`'s state and `resume_state`, a JSON object), then history.json and loss.png.
  void save_epoch(const models::Model& model, const optim::Optimizer& optimizer,
                  const std::vector<EpochRecord>& history, const std::string& resume_state);
  /// After phase 1: vqvae.safetensors.
  void save_pretrained(const models::VQVAE& vqvae, const std::vector<EpochRecord>& history);

 private:
  models::CheckpointInfo info_for(const EpochRecord& record,
                                  const std::vector<EpochRecord>& history) const;

  std::filesystem::path dir_;
  models::CheckpointInfo info_;
  TrainOptions options_;
  std::vector<int> snapshot_epochs_;
};

}  // namespace vqgrasp::train
