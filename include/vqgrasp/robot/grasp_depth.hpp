// Depth readings of a grasp from a depth image (CV_32FC1, metres along the optical axis): at its
// centre, the median over the grasp's middle third (where the target maps are drawn, between the
// jaws); and at the table, where the jaws come down on either side of the object. Pixels that are
// 0 or not finite are holes and are skipped.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::robot {

struct DepthReading {
  double depth_m = 0.0;
  int pixels = 0;  ///< valid pixels the median was taken over
};

/// The median of the valid depth pixels inside `region`; nullopt when there is none.
std::optional<DepthReading> median_depth(const cv::Mat& depth, const grasp::GraspRectangle& region);

/// median_depth over the grasp's middle third. ValueError unless `depth` is CV_32FC1.
std::optional<DepthReading> centre_depth(const cv::Mat& depth, const grasp::Grasp& grasp);

/// The table's depth under the jaws: the median over each jaw's strip (the outer sixth of the
/// opening at either end), the deeper of the two (the other may see the object's side).
/// nullopt when neither strip has a valid pixel.
std::optional<DepthReading> jaw_depth(const cv::Mat& depth, const grasp::Grasp& grasp);

}  // namespace vqgrasp::robot
