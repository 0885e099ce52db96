// The command-line options that define how a run trains, shared by train_rggcnn2 and
// sweep_ratios: epochs, batches, learning rates and their schedule, crop and size, input kind,
// augmentation, loader threads, validation share, width loss, early stopping, model options and
// the convolutions' precision.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::tools {

/// What the options hold as text until apply_training_flags turns it into TrainOptions.
struct TrainingFlags {
  std::string model_options = "{}";
  std::string input = "rgb";
  std::string lr_schedule = "constant";
  std::string width_loss = "every-pixel";
  std::string precision;  ///< "": the precision in effect (VQG_PRECISION's, else fp32)
  bool augment = false;
};

/// Adds the options to `app`, writing into `options` and `flags`; returns them (so a caller can
/// tell whether any was given).
std::vector<CLI::Option*> add_training_flags(CLI::App& app, train::TrainOptions& options,
                                             TrainingFlags& flags);

/// The split a --split names over `dataset`; UsageError when it is malformed.
data::Split split_for_flag(const data::GraspDataset& dataset, const std::string& spec);

/// Moves the text-valued flags into `options`; UsageError for a bad --lr-schedule. The precision
/// is the one in effect after --precision (set_conv_precision: fp32 for bf16 on a CPU without
/// it, said in one line), so that the run records the precision it trains in.
void apply_training_flags(const TrainingFlags& flags, train::TrainOptions& options);

}  // namespace vqgrasp::tools
