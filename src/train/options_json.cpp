// TrainOptions <-> JSON.
#include "vqgrasp/train/options_json.hpp"

#include <nlohmann/json.hpp>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {
using nlohmann::json;

std::string options_json(const TrainOptions& o) {
  const data::CropOptions& c = o.sample.crop;
  return json{{"model", o.model},
              {"model_options", json::parse(o.model_options.empty() ? "{}" : o.model_options)},
              {"labelled_ratio", o.labelled_ratio},
              {"pretrain_epochs", o.pretrain_epochs},
              {"grasp_epochs", o.grasp_epochs},
              {"pretrain_learning_rate", o.pretrain_learning_rate},
              {"normalise_reconstruction", o.normalise_reconstruction},
              {"match_decoder_scale", o.match_decoder_scale},
              {"grasp_learning_rate", o.grasp_learning_rate},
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
              {"seed", o.seed},
              {"pretrained", o.pretrained.string()},
              {"pretrain_only", o.pretrain_only}}
      .dump();
}

TrainOptions options_from_json(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    TrainOptions o;
    o.model = j.at("model").get<std::string>();
    o.model_options = j.at("model_options").dump();
    o.labelled_ratio = j.at("labelled_ratio").get<double>();
    o.pretrain_epochs = j.at("pretrain_epochs").get<int>();
    o.grasp_epochs = j.at("grasp_epochs").get<int>();
    o.pretrain_learning_rate = j.at("pretrain_learning_rate").get<double>();
    o.normalise_reconstruction = j.at("normalise_reconstruction").get<bool>();
    o.grasp_learning_rate = j.at("grasp_learning_rate").get<double>();
    // Runs written before the option existed had the plain re-initialisation.
    o.match_decoder_scale = j.value("match_decoder_scale", false);
    o.lr_schedule = LrSchedule::parse(j.at("lr_schedule").get<std::string>());
    o.batch_size = j.at("batch_size").get<int>();
    o.grasp_batches_per_epoch = j.at("grasp_batches_per_epoch").get<std::size_t>();
    o.workers = j.at("workers").get<int>();
    o.sample.input = data::parse_input_kind(j.at("input").get<std::string>());
    const json& c = j.at("crop");
    o.sample.crop.crop_size = c.at("crop_size").get<int>();
    o.sample.crop.output_size = c.at("output_size").get<int>();
    o.sample.crop.random_rotate = c.at("random_rotate").get<bool>();
    o.sample.crop.random_zoom = c.at("random_zoom").get<bool>();
    o.sample.crop.zoom_min = c.at("zoom_min").get<double>();
    o.sample.crop.zoom_max = c.at("zoom_max").get<double>();
    o.sample.width_scale = j.at("width_scale").get<double>();
    o.validation_share = j.at("validation_share").get<double>();
    o.seed = j.at("seed").get<std::uint64_t>();
    o.pretrained = j.at("pretrained").get<std::string>();
    o.pretrain_only = j.at("pretrain_only").get<bool>();
    return o;
  } catch (const json::exception& e) {
    throw ValueError(source + ": the training options are not readable: " + e.what());
  } catch (const ValueError& e) {
    throw ValueError(source + ": the training options are not readable: " + e.what());
  }
}

}  // namespace vqgrasp::train
