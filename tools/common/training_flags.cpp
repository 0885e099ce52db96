// The shared training options of the tools.
#include "training_flags.hpp"

#include "tool_app.hpp"

#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::tools {

std::vector<CLI::Option*> add_training_flags(CLI::App& app, train::TrainOptions& options,
                                             TrainingFlags& flags) {
  return {
      app.add_option("--options", flags.model_options, "model options as a JSON object"),
      app.add_option("--pretrain-epochs", options.pretrain_epochs, "phase 1 epochs (cascades)")
          ->check(at_least(0)),
      app.add_option("--epochs", options.grasp_epochs, "phase 2 epochs")->check(at_least(1)),
      app.add_option("--batch", options.batch_size, "batch size")->check(at_least(1)),
      app.add_option("--batches-per-epoch", options.grasp_batches_per_epoch,
                     "phase 2 batches per epoch, each from fresh shuffles and augmentation "
                     "(default: one pass over the labelled images)"),
      app.add_option("--lr", options.grasp_learning_rate, "phase 2 learning rate (Adam)"),
      app.add_option("--pretrain-lr", options.pretrain_learning_rate,
                     "phase 1 learning rate (Adam)"),
      app.add_flag("--match-decoder-scale", options.match_decoder_scale,
                   "cascades: scale the re-initialised decoder's output to the input's spread on "
                   "the first phase-2 batch (default: the paper's plain re-initialisation)"),
      app.add_option("--lr-schedule", flags.lr_schedule,
                     "constant, cosine or step:E:G (times G every E epochs), over each phase's "
                     "epochs"),
      app.add_option("--crop", options.sample.crop.crop_size, "side of the crop about the grasps")
          ->check(CLI::Range(32, 4096)),
      app.add_option("--size", options.sample.crop.output_size,
                     "network input side (default: the crop side)")
          ->check(CLI::Range(0, 4096)),
      app.add_option("--input", flags.input, "rgb (the paper's), depth or rgbd")
          ->check(CLI::IsMember({"rgb", "depth", "rgbd"})),
      app.add_flag("--augment", flags.augment,
                   "random 90-degree rotations and zoom in [--zoom-min, 1]"),
      app.add_option("--zoom-min", options.sample.crop.zoom_min,
                     "--augment's strongest zoom: a window of this share of the crop, magnified "
                     "to fill it (default 0.5, as GGCNN; 1: rotations only)")
          ->check(CLI::Range(0.1, 1.0)),
      app.add_option("--workers", options.workers, "loader threads")->check(at_least(1)),
      app.add_option("--val-share", options.validation_share,
                     "share of the training images held back and scored after every phase-2 "
                     "epoch (best.safetensors keeps the best); 0: none")
          ->check(CLI::Range(0.0, 0.9)),
      app.add_option("--width-loss", flags.width_loss,
                     "phase 2's width error: every-pixel (GGCNN's) or grasp-pixels (only where "
                     "the quality target is positive, the widths detection reads)")
          ->check(CLI::IsMember({"every-pixel", "grasp-pixels"})),
      app.add_option("--patience", options.patience,
                     "stop phase 2 once this many epochs in a row have not raised the best "
                     "validation accuracy (default 0: run every epoch)")
          ->check(at_least(0)),
      add_precision_option(app, flags.precision),
  };
}

data::Split split_for_flag(const data::GraspDataset& dataset, const std::string& spec) {
  try {
    return data::make_split(dataset, spec);
  } catch (const ValueError& e) {
    throw UsageError(e.what());
  }
}

void apply_training_flags(const TrainingFlags& flags, train::TrainOptions& options) {
  options.model_options = flags.model_options;
  options.sample.input = data::parse_input_kind(flags.input);
  options.width_loss = train::parse_width_loss(flags.width_loss);
  options.sample.crop.random_rotate = options.sample.crop.random_zoom = flags.augment;
  options.precision = flags.precision.empty()
                          ? conv_precision()
                          : set_conv_precision(parse_conv_precision(flags.precision));
  try {
    options.lr_schedule = train::LrSchedule::parse(flags.lr_schedule);
  } catch (const ValueError& e) {
    throw UsageError("--lr-schedule: " + std::string(e.what()));
  }
}

}  // namespace vqgrasp::tools
