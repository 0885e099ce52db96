// Which square window of an image the detector looks at, as one value that tools and the robot
// planner pass along: the image centre (default), the square about a region of interest, or the
// window about a given point. One function runs GraspDetector on it, so every caller that is
// given the same window detects the same grasps.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "vqgrasp/detect/detector.hpp"

namespace vqgrasp::detect {

struct DetectionWindow {
  std::optional<cv::Rect2d> roi;      ///< the square about its centre, side its larger side
  std::optional<cv::Point2d> centre;  ///< the detector's crop_size about this point
};

/// detector.detect / detect_at for the window; ValueError when both roi and centre are set.
Detection detect_in_window(const GraspDetector& detector, const cv::Mat& bgr, const cv::Mat& depth,
                           const DetectionWindow& window = {});

}  // namespace vqgrasp::detect
