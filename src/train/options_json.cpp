// TrainOptions <-> JSON.
#include "vqgrasp/train/options_json.hpp"

#include <nlohmann/json.hpp>

#include "../nn/json_options.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {
using nlohmann::json;

namespace {
// j[key], which must be there and hold exactly a T.
template <typename T>
T get(const json& j, const char* key) {
  return detail::get_exactly<T>(j.at(key), std::string("'") + key + "'");
}
}  // namespace

std::string options_json(const TrainOptions& o) {
  const data::CropOptions& c = o.sample.crop;
  json j{{"model", o.model},
         {"model_options", json::parse(o.model_options.empty() ? "{}" : o.model_options)},
         {"labelled_ratio", o.labelled_ratio},
         {"pretrain_epochs", o.pretrain_epochs},
         {"grasp_epochs", o.grasp_epochs},
         {"pretrain_learning_rate", o.pretrain_learning_rate},
         {"normalise_reconstruction", o.normalise_reconstruction},
         {"match_decoder_scale", o.match_decoder_scale},
         {"grasp_learning_rate", o.grasp_learning_rate},
         {"width_loss", to_string(o.width_loss)},
         {"lr_schedule", o.lr_schedule.to_string()},
         {"batch_size", o.batch_size},
         {"grasp_batches_per_epoch", o.grasp_batches_per_epoch},
         {"workers", o.workers},
         {"input", data::to_string(o.sample.input)},
         {"crop",
          {{"crop_size", c.crop_size},
           {"output_size", c.output_size},
           {"random_rotate", c.random_rotate},
           {"random_zoom", c.random_zoom},
           {"zoom_min", c.zoom_min},
           {"zoom_max", c.zoom_max}}},
         {"width_scale", o.sample.width_scale},
         {"validation_share", o.validation_share},
         {"patience", o.patience},
         {"seed", o.seed},
         {"pretrained", o.pretrained.string()},
         {"pretrain_only", o.pretrain_only}};
  // Only when given (and bf16), so that the options of runs from before them read back the same.
  if (!o.init.empty()) j["init"] = o.init.string();
  if (!o.labelled_first.empty()) j["labelled_first"] = o.labelled_first;
  if (o.precision != ConvPrecision::fp32) j["precision"] = to_string(o.precision);
  return j.dump();
}

TrainOptions options_from_json(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    TrainOptions o;
    o.model = get<std::string>(j, "model");
    o.model_options = j.at("model_options").dump();
    o.labelled_ratio = get<double>(j, "labelled_ratio");
    o.pretrain_epochs = get<int>(j, "pretrain_epochs");
    o.grasp_epochs = get<int>(j, "grasp_epochs");
    o.pretrain_learning_rate = get<double>(j, "pretrain_learning_rate");
    o.normalise_reconstruction = get<bool>(j, "normalise_reconstruction");
    o.grasp_learning_rate = get<double>(j, "grasp_learning_rate");
    // Runs written before the option existed had GGCNN's width loss.
    o.width_loss = j.contains("width_loss") ? parse_width_loss(get<std::string>(j, "width_loss"))
                                            : WidthLoss::kEveryPixel;
    // Runs written before the option existed had the plain re-initialisation.
    o.match_decoder_scale =
        j.contains("match_decoder_scale") && get<bool>(j, "match_decoder_scale");
    o.lr_schedule = LrSchedule::parse(get<std::string>(j, "lr_schedule"));
    o.batch_size = get<int>(j, "batch_size");
    o.grasp_batches_per_epoch = get<std::size_t>(j, "grasp_batches_per_epoch");
    o.workers = get<int>(j, "workers");
    o.sample.input = data::parse_input_kind(get<std::string>(j, "input"));
    const json& c = j.at("crop");
    o.sample.crop.crop_size = get<int>(c, "crop_size");
    o.sample.crop.output_size = get<int>(c, "output_size");
    o.sample.crop.random_rotate = get<bool>(c, "random_rotate");
    o.sample.crop.random_zoom = get<bool>(c, "random_zoom");
    o.sample.crop.zoom_min = get<double>(c, "zoom_min");
    o.sample.crop.zoom_max = get<double>(c, "zoom_max");
    o.sample.width_scale = get<double>(j, "width_scale");
    o.validation_share = get<double>(j, "validation_share");
    o.patience = j.contains("patience") ? get<int>(j, "patience") : 0;  // runs before it had none
    o.seed = get<std::uint64_t>(j, "seed");
    o.pretrained = get<std::string>(j, "pretrained");
    o.pretrain_only = get<bool>(j, "pretrain_only");
    if (j.contains("init")) o.init = get<std::string>(j, "init");
    if (j.contains("labelled_first"))
      o.labelled_first = get<std::vector<std::string>>(j, "labelled_first");
    // Absent: fp32 (and every run from before the option).
    if (j.contains("precision")) {
      const std::string precision = get<std::string>(j, "precision");
      try {
        o.precision = parse_conv_precision(precision);
      } catch (const ValueError& e) {
        throw ValueError(std::string("'precision': ") + e.what());
      }
    }
    return o;
  } catch (const json::exception& e) {
    throw ValueError(source + ": the training options are not readable: " + e.what());
  } catch (const ValueError& e) {
    throw ValueError(source + ": the training options are not readable: " + e.what());
  }
}

}  // namespace vqgrasp::train
