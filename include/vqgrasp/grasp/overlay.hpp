// Pictures of a detection for people: grasp rectangles drawn over the image (ground truth in
// green, predictions in red, the best one thicker, finger edges marked) and the Q, angle and
// width maps as colour heat maps beside it.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/grasp/post_process.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::grasp {

/// A copy of `bgr` (CV_8UC3) with `truths` in green and `predictions` (best first) in red.
cv::Mat draw_grasps(const cv::Mat& bgr, const std::vector<GraspRectangle>& truths,
                    const std::vector<GraspRectangle>& predictions);

/// A CV_8UC3 heat map of a CV_32FC1 map over [low, high] (values outside are clipped) with
/// OpenCV's `colormap`, labelled with `title`.
cv::Mat heat_map(const cv::Mat& map, double low, double high, int colormap, const char* title);

/// draw_grasps, followed to the right (when maps.quality is not empty) by heat maps of Q in
/// [0, 1], angle in [-pi/2, pi/2] and width in [0, 150] pixels, each scaled to the image height.
cv::Mat overlay_panel(const cv::Mat& bgr, const std::vector<GraspRectangle>& truths,
                      const std::vector<GraspRectangle>& predictions,
                      const DetectionMaps& maps = {});

}  // namespace vqgrasp::grasp
