// One training example from a Cornell sample: the crop (with random rotation and zoom when
// asked), the normalised input planes and, for a labelled sample, the network targets drawn from
// the transformed positive rectangles. An unlabelled sample exposes its image only: its crop is
// centred on the image, not on grasps it is not supposed to have.
#pragma once

#include <vector>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/crop.hpp"
#include "vqgrasp/data/inputs.hpp"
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
