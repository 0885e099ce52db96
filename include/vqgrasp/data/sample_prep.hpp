// One training example from a sample: the crop (with random rotation and zoom when asked), the
// normalised input planes and, for a labelled sample, the network targets drawn from the
// transformed positive rectangles. The window follows the sample's framing: a Cornell sample's
// crop_size window about its grasps (an unlabelled one's about the image centre: it has no grasps
// it is supposed to have), a Jacquard sample's whole image about its centre, resized to the crop
// options' output side (output_size, else crop_size), as dougsm/ggcnn frames Jacquard.
#pragma once

#include <vector>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/data/crop.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/data/sample.hpp"
#include "vqgrasp/grasp/target_maps.hpp"

namespace vqgrasp::data {

struct SampleOptions {
  InputKind input = InputKind::kRgb;
  CropOptions crop;
  double width_scale = grasp::kDefaultWidthScale;
};

struct PreparedSample {
  CropTransform transform;
  std::vector<float> input;  ///< input_channels x size x size, row-major
  bool labelled = false;
  grasp::NetworkMaps<cv::Mat> targets;           ///< labelled only; size x size each
  std::vector<grasp::GraspRectangle> positives;  ///< labelled only; in output pixels
};

/// Reads the sample's image (and depth when the input needs it) and prepares it.
PreparedSample prepare_sample(const Sample& sample, const SampleOptions& options, bool labelled,
                              Generator& rng);

}  // namespace vqgrasp::data
