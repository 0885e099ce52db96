// Preprocessing as checkpoint metadata: writing and checked reading.
#include "vqgrasp/data/preprocessing.hpp"

#include <cmath>
#include <cstdio>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
std::string exact(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// Crops of `side` pixels fed as they are, as the released networks were trained.
SampleOptions unresized_crops(InputKind input, int side) {
  SampleOptions o;
  o.input = input;
  o.crop.crop_size = side;
  o.crop.output_size = side;
  return o;
}
}  // namespace

std::map<std::string, std::string> preprocessing_metadata(const SampleOptions& options) {
  const CropOptions& crop = options.crop;
  return {{"input", to_string(options.input)},
          {"crop_size", std::to_string(crop.crop_size)},
          {"input_size", std::to_string(crop.output_size > 0 ? crop.output_size : crop.crop_size)},
          {"width_scale", exact(options.width_scale)},
          {"normalisation", kNormalisation}};
}

SampleOptions dougsm_ggcnn_preprocessing() {
  return unresized_crops(InputKind::kDepth, 300);
}

SampleOptions skumra_grconvnet_preprocessing() {
  return unresized_crops(InputKind::kRgbd, 224);
}

StoredPreprocessing read_preprocessing(const std::map<std::string, std::string>& metadata,
                                       const std::string& file) {
  StoredPreprocessing stored;
  const auto value = [&](const char* key) -> const std::string* {
    const auto it = metadata.find(key);
    return it == metadata.end() ? nullptr : &it->second;
  };
  const auto bad = [&](const char* key, const std::string& text, const char* what) {
    return FileError(file, std::string("metadata ") + key + " '" + text + "' is not " + what);
  };
  const auto number = [&](const char* key, const char* what) -> std::optional<double> {
    const std::string* text = value(key);
    if (!text) return std::nullopt;
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(*text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text->size() || !std::isfinite(v) || v <= 0)
      throw bad(key, *text, what);
    return v;
  };
  for (const auto& [key, field] :
       {std::pair{"crop_size", &stored.crop_size}, std::pair{"input_size", &stored.input_size}}) {
    const std::optional<double> v = number(key, "a positive whole number");
    if (!v) continue;
    if (*v != std::floor(*v) || *v > 1 << 20)
      throw bad(key, *value(key), "a positive whole number");
    *field = static_cast<int>(*v);
  }
  stored.width_scale = number("width_scale", "a positive number");
  stored.width_calibration = number(kWidthCalibrationKey, "a positive number");
  if (const std::string* text = value("input")) {
    try {
      stored.input = parse_input_kind(*text);
    } catch (const ValueError&) {
      throw bad("input", *text, "rgb, depth or rgbd");
    }
  }
  if (const std::string* text = value("normalisation")) stored.normalisation = *text;
  return stored;
}

}  // namespace vqgrasp::data
