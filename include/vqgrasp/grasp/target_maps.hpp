// Training targets drawn from positive grasp rectangles, as GGCNN draws them: over the middle
// third of each rectangle along its grasp axis, Q = 1, angle = the rectangle's angle and
// width = its opening in pixels (later rectangles overwrite earlier ones where they overlap).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/grasp/network_maps.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::grasp {

/// Maps of one image, each CV_32FC1 of the image's size; zero where no grasp is drawn.
struct TargetMaps {
  cv::Mat quality;  ///< 1 inside a grasp's middle third, else 0.
  cv::Mat angle;    ///< radians in [-pi/2, pi/2).
  cv::Mat width;    ///< the gripper opening in pixels.
};

/// GGCNN's normalisation of the width map: 150 pixels map to 1.
inline constexpr double kDefaultWidthScale = 150.0;

TargetMaps draw_targets(const std::vector<GraspRectangle>& positives, const cv::Size& size);

/// The four maps a network is trained on, each CV_32FC1; the width clipped to [0, 1].
NetworkMaps<cv::Mat> network_targets(const TargetMaps& maps,
                                     double width_scale = kDefaultWidthScale);

}  // namespace vqgrasp::grasp
