// The two-phase training of the RGGCNN papers. Phase 1 (cascades only): the VQ-VAE learns to
// reconstruct every training image, labelled or not. Phase 2: the encoder, pre-quantisation conv
// and quantizer are frozen, the decoder is re-initialised, and decoder + grasp network learn the
// grasp maps from the labelled images only. The plain GGCNN and GGCNN2 baselines run phase 2
// alone, on the same labelled images. Phase 1 can run alone, or be taken from an earlier run (the
// paper pretrains once, whatever the labelled ratio); a run that writes its files into a folder
// can be stopped after any epoch and resumed to the same weights an uninterrupted run ends with.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/sample_prep.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/model.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/train/losses.hpp"
#include "vqgrasp/train/lr_schedule.hpp"

namespace vqgrasp::train {

struct TrainOptions {
  std::string model = "rggcnn2";  ///< ggcnn, ggcnn2, rggcnn or rggcnn2
  std::string model_options = "{}";
  double labelled_ratio = 1.0;  ///< n1 / (n1 + n2) of the training images, in (0, 1]
  /// Images to label first, by id ("<folder>/<name>", data::image_id), in order: the labelled
  /// share is the first n1 of the training images in this order, then in the seeded one
  /// (data::partition_labelled), e.g. the images a network is least sure of. ValueError naming an
  /// id that is not one of the run's training images (the validation images are held back).
  std::vector<std::string> labelled_first;
  int pretrain_epochs = 10;  ///< phase 1 (cascades only)
  int grasp_epochs = 20;     ///< phase 2
  /// 3e-4: on real Cornell images phase 1 at 1e-3 has a loss spike in its second epoch, at 3e-4
  /// none (docs/accuracy.md §8).
  double pretrain_learning_rate = 3e-4;
  /// Phase 1 weighs the reconstruction by 1 / the batch's variance (see inverse_variance).
  bool normalise_reconstruction = true;
  double grasp_learning_rate = 1e-3;
  /// Phase 2's width term: GGCNN's error over every pixel, or over the grasp pixels alone.
  WidthLoss width_loss = WidthLoss::kEveryPixel;
  /// Phase 2 of a cascade: on the first batch, scale the re-initialised decoder's last layer so
  /// its output spreads like the input image (Cascade::match_decoder_output_scale). Off: the
  /// paper's plain re-initialisation.
  bool match_decoder_scale = false;
  /// The learning rate over each phase's epochs (both phases, each over its own epoch count).
  LrSchedule lr_schedule;
  int batch_size = 8;
  /// Phase 2 batches per epoch, drawn from fresh shuffles (0: one pass over the labelled images).
  std::size_t grasp_batches_per_epoch = 0;
  int workers = 2;  ///< loader threads
  data::SampleOptions sample;
  /// Share of the training images held back for validation (never trained on, in either phase):
  /// after every phase-2 epoch they are scored with evaluate_iou's detector and Cornell metric
  /// (top-1, exact IoU), recorded as the metrics val_accuracy, val_ci_low and val_ci_high.
  /// Rounded to a count; 0 images (or a share of 0) means no validation.
  double validation_share = 0.1;
  /// Phase 2 stops early once this many epochs in a row have not raised the best validation
  /// accuracy, counted from the first epoch that scores above 0 (0: never; needs validation
  /// images). A resumed run stops at the same epoch.
  int patience = 0;
  std::uint64_t seed = 0;
  /// Cascades: phase 2 starts from this phase-1 checkpoint (a "vqvae" model, e.g. an earlier
  /// run's vqvae.safetensors, or a cascade's) instead of running phase 1. ValueError naming the
  /// file when it holds no VQ-VAE of this model's shape.
  std::filesystem::path pretrained;
  /// Cascades: run phase 1 alone (its result is the run's vqvae.safetensors).
  bool pretrain_only = false;
  /// GGCNN and GGCNN2: phase 2 starts from this checkpoint's weights (a trained or imported one
  /// of the same model and options) instead of a fresh initialisation: fine-tuning. ValueError
  /// for a cascade (whose phase 2 starts from --pretrained), FileError naming the file when its
  /// weights do not fit the model.
  std::filesystem::path init;
  /// The convolutions' precision while the run trains and validates (set_conv_precision: bf16
  /// falls back to fp32, in one line, on a CPU without AVX-512 BF16); the weights, optimiser
  /// state, losses, codebook and checkpoints are float32 in both.
  ConvPrecision precision = ConvPrecision::fp32;
};

/// Named figures of one batch (or their means over an epoch): the loss's parts, and in phase 1
/// the codebook's perplexity and the share of codes in use.
using Metrics = std::vector<std::pair<std::string, double>>;

/// One finished epoch: phase "pretrain" or "grasp", mean loss over its batches and the means of
/// the batches' metrics (phase 1: reconstruction, quantizer, perplexity, codes_used; phase 2:
/// quality, cos2, sin2, width).
struct EpochRecord {
  std::string phase;
  int epoch = 0;
  double mean_loss = 0.0;
  std::size_t images = 0;
  double seconds = 0.0;  ///< the whole epoch, validation included
  Metrics metrics;
  double train_seconds = 0.0;      ///< the training steps alone (images / train_seconds: images/s)
  double allreduce_seconds = 0.0;  ///< of train_seconds, summing gradients over ranks

  /// The value of the metric `name`, or nothing when the epoch did not record it.
  std::optional<double> metric(const std::string& name) const {
    for (const auto& [key, value] : metrics)
      if (key == name) return value;
    return std::nullopt;
  }
};

struct TrainingRun {
  std::shared_ptr<models::Model> model;
  std::vector<std::size_t> validation;  ///< the held-back validation images
  data::Partition partition;            ///< which of the other training images were labelled
  std::vector<EpochRecord> history;     ///< a resumed run's includes the epochs before
  /// False when RunOutput::stop_after_epochs stopped the run early.
  bool finished = true;
  /// The best phase-2 validation accuracy (-1 without validation or phase 2).
  double best_val_accuracy = -1.0;
};

/// The images a run of `options` on `train` uses: the validation images it holds back (a seeded
/// choice), the others, and their partition into labelled and unlabelled (labelled_first, then
/// the seeded order), the same for every run of these options on these images. ValueError when
/// no image is left after validation or an image to label first is not among the others.
struct RunImages {
  std::vector<std::size_t> validation;
  std::vector<std::size_t> training;  ///< the others: phase 1's images
  data::Partition partition;          ///< of `training`
};
RunImages run_images(const data::GraspDataset& dataset, const std::vector<std::size_t>& train,
                     const TrainOptions& options);

/// The highest val_accuracy among the phase-2 epochs of `history`, -1 when none has one.
double best_val_accuracy(const std::vector<EpochRecord>& history);

/// The phase-2 epochs of `history` with a val_accuracy after the first one that reached the
/// best: the epochs that did not raise it, which `patience` counts. 0 while the best is 0 (a
/// cascade's phase 2 can score nothing for its first epochs) or no epoch has a val_accuracy.
int epochs_since_best(const std::vector<EpochRecord>& history);

/// Where a run writes its files (see run_folder.hpp) and when it stops early.
struct RunOutput {
  std::filesystem::path dir;  ///< "" writes no files
  /// Metadata every checkpoint carries besides what training fills in (the split, held-out
  /// ids, ...).
  models::CheckpointInfo info;
  /// Stop, as if killed, once this many epochs (both phases, a resumed run's earlier ones
  /// included) are finished and written (0: never).
  int stop_after_epochs = 0;
  /// Phase-2 epochs after which the model's weights are also written as a snapshot
  /// (run_folder.hpp's snapshot_path); the run itself does not depend on them.
  std::vector<int> snapshot_epochs;
};

/// Called after each epoch, once its files are written (for logs or plots); on the root rank only.
/// Returning false stops the run there, as RunOutput::stop_after_epochs does (on every rank; the
/// run is not finished and can be resumed).
using EpochCallback = std::function<bool(const EpochRecord&, models::Model&)>;

/// Trains on the samples `train` of `dataset` (less the validation share). A progress line per
/// epoch goes to stderr, with the validation accuracy in phase 2.
/// Data-parallel over `ranks` (every rank calls it alike): each rank prepares its shard of every
/// batch (the batches and their order are those of one process), the loss is weighted by the
/// shard's share and the gradients summed over the ranks each step, so every rank takes the same
/// step; phase 1's reconstruction weight and codebook follow the whole batch. The root alone
/// writes the run folder, prints progress and scores the validation images (sent to the others).
/// Each batch must have at least one image per rank (ValueError otherwise).
/// Throws ValueError for an unknown model name, a ratio outside (0, 1] or options that do not
/// fit the model (pretrained or pretrain_only for a model without phase 1).
TrainingRun train_two_phase(const data::GraspDataset& dataset,
                            const std::vector<std::size_t>& train, const TrainOptions& options,
                            const RunOutput& output = {}, const EpochCallback& on_epoch = {},
                            const Communicator& ranks = Communicator::self());

/// Continues the run whose files are in output.dir from its last.safetensors (the options it was
/// started with, the model and optimiser state, the epoch, the codebook's restart state and the
/// history), on the same dataset and training images (read_run tells which). A run resumed
/// after any epoch ends with the weights of an uninterrupted one. FileError naming the file when
/// the folder holds no resumable checkpoint; ValueError when `train` is not the run's. Every rank
/// reads the folder (which the root wrote).
TrainingRun resume_two_phase(const data::GraspDataset& dataset,
                             const std::vector<std::size_t>& train, const RunOutput& output,
                             const EpochCallback& on_epoch = {},
                             const Communicator& ranks = Communicator::self());

}  // namespace vqgrasp::train
