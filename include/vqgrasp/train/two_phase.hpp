// The two-phase training of the RGGCNN papers. Phase 1 (cascades only): the VQ-VAE learns to
// reconstruct every training image, labelled or not. Phase 2: the encoder, pre-quantisation conv
// and quantizer are frozen, the decoder is re-initialised, and decoder + grasp network learn the
// grasp maps from the labelled images only. The plain GGCNN and GGCNN2 baselines run phase 2
// alone, on the same labelled images.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/sample_prep.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/models/model.hpp"

namespace vqgrasp::train {

struct TrainOptions {
  std::string model = "rggcnn2";  ///< ggcnn, ggcnn2, rggcnn or rggcnn2
  std::string model_options = "{}";
  double labelled_ratio = 1.0;  ///< n1 / (n1 + n2) of the training images, in (0, 1]
  int pretrain_epochs = 10;     ///< phase 1 (cascades only)
  int grasp_epochs = 20;        ///< phase 2
  double pretrain_learning_rate = 1e-3;
  /// Phase 1 weighs the reconstruction by 1 / the batch's variance (see inverse_variance).
  bool normalise_reconstruction = true;
  double grasp_learning_rate = 1e-3;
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
  std::uint64_t seed = 0;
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
  double seconds = 0.0;
  Metrics metrics;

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
  std::vector<EpochRecord> history;
};

/// Called after each epoch (for checkpoints, logs or plots).
using EpochCallback = std::function<void(const EpochRecord&, models::Model&)>;

/// Trains on the samples `train` of `dataset` (less the validation share). A progress line per
/// epoch goes to stderr, with the validation accuracy in phase 2.
/// Throws ValueError for an unknown model name or a ratio outside (0, 1].
TrainingRun train_two_phase(const data::CornellDataset& dataset,
                            const std::vector<std::size_t>& train, const TrainOptions& options,
                            const EpochCallback& on_epoch = {});

}  // namespace vqgrasp::train
