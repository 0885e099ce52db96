// The preprocessing a model was trained with, as checkpoint metadata: the input kind, the crop
// side, the network input side, the width scale, the name of the input normalisation and the
// width calibration. Training writes them; the detector reads them back, so
// an image is prepared exactly as in training.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/data/sample_prep.hpp"

namespace vqgrasp::data {

/// The one input normalisation of this library (see inputs.hpp): RGB / 255 minus the image's
/// mean, depth minus its mean clipped to [-1, 1].
inline constexpr const char* kNormalisation = "ggcnn";

/// What a checkpoint's metadata says; a key it lacks (older checkpoints) stays empty.
struct StoredPreprocessing {
  std::optional<InputKind> input;
  std::optional<int> crop_size;
  std::optional<int> input_size;
  std::optional<double> width_scale;
  std::optional<std::string> normalisation;
  /// The factor detection multiplies the width scale by ("width_calibration"): 1 / the median
  /// ratio of detected to true opening on the images whose labels training used.
  std::optional<double> width_calibration;
};

/// The metadata key of StoredPreprocessing::width_calibration.
inline constexpr const char* kWidthCalibrationKey = "width_calibration";

/// Metadata entries "input", "crop_size", "input_size", "width_scale" and "normalisation" for
/// samples prepared with `options`.
std::map<std::string, std::string> preprocessing_metadata(const SampleOptions& options);

/// What dougsm/ggcnn trained its released GG-CNN and GG-CNN2 on: depth, 300 x 300 crops fed as
/// they are (the library's normalisation, as GGCNN's).
SampleOptions dougsm_ggcnn_preprocessing();
/// What skumra/robotic-grasping trained its released GR-ConvNet3 on: RGB-D (depth first), 224 x
/// 224 crops fed as they are, the same normalisation as GGCNN's.
SampleOptions skumra_grconvnet_preprocessing();

/// Reads those entries and "width_calibration" from `metadata` (other keys are ignored). FileError
/// naming `file` and the key when a value is malformed: an unknown input kind, a size that is not
/// a positive whole number, a width scale or calibration that is not a positive number.
StoredPreprocessing read_preprocessing(const std::map<std::string, std::string>& metadata,
                                       const std::string& file);

}  // namespace vqgrasp::data
