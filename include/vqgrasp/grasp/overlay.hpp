// Pictures of a detection for people: grasp rectangles drawn over the image (ground truth in
// green, predictions in red, the best one thicker, finger edges marked) and the Q, angle and
// width maps as colour heat maps beside it, each above a colour bar with its scale and unit.
#pragma once

#include <opencv2/core.hpp>
#include <string>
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

/// The height of a colour bar (its ramp and labels), which overlay_panel adds below the image.
inline constexpr int kColourBarHeight = 34;

/// A CV_8UC3 strip `width` wide and kColourBarHeight tall: `colormap` from `low` (left) to `high`
/// (right), and below it the values at both ends (set in by 8 pixels, so that bars side by side
/// keep their labels apart) and the middle, `scale` times each value (radians shown in degrees,
/// say), with `unit` after the last.
cv::Mat colour_bar(int width, double low, double high, int colormap, double scale,
                   const std::string& unit);

/// draw_grasps, followed to the right (when maps.quality is not empty) by heat maps of Q in
/// [0, 1], angle in [-90, 90] degrees and width in [0, 150] pixels, each scaled to the image
/// height and above its colour bar (the image gets a white strip of the same height below it).
cv::Mat overlay_panel(const cv::Mat& bgr, const std::vector<GraspRectangle>& truths,
                      const std::vector<GraspRectangle>& predictions,
                      const DetectionMaps& maps = {});

}  // namespace vqgrasp::grasp
