// From a network's four output maps to the maps grasps are read from, as GGCNN's
// post_process_output does it: Q as is; angle = atan2(sin 2θ, cos 2θ) / 2; width × 150; then
// Gaussian filters (σ = 2 on Q and angle, σ = 1 on width) with scipy's semantics (kernel
// truncated at 4σ, borders extended by repeating the edge pixel: 'nearest').
#pragma once

#include <opencv2/core.hpp>

#include "vqgrasp/grasp/target_maps.hpp"

namespace vqgrasp::grasp {

/// The maps detection works on, each CV_32FC1.
struct DetectionMaps {
  cv::Mat quality;
  cv::Mat angle;  ///< radians in [-pi/2, pi/2] before filtering
  cv::Mat width;  ///< the gripper opening in pixels
};

struct PostProcessOptions {
  double width_scale = kDefaultWidthScale;
  double quality_sigma = 2.0;
  double angle_sigma = 2.0;
  double width_sigma = 1.0;
};

/// scipy.ndimage.gaussian_filter(image, sigma, mode='nearest', truncate=4) (what skimage's
/// gaussian calls), computed in double precision; a CV_32FC1 result. sigma <= 0 copies.
cv::Mat gaussian_filter(const cv::Mat& image, double sigma, double truncate = 4.0);

/// A network's raw outputs for one image: four CV_32FC1 maps of one size (ShapeError naming the
/// sizes otherwise).
DetectionMaps post_process(const NetworkMaps<cv::Mat>& output,
                           const PostProcessOptions& options = {});

}  // namespace vqgrasp::grasp
