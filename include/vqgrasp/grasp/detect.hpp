// Grasps from post-processed maps, as GGCNN's detect_grasps does it: the local maxima of Q found
// like scikit-image's peak_local_max (min_distance, threshold, border exclusion, highest first),
// each read out as a grasp (centre, angle, opening = width-map value, jaw = opening / 2) and
// mapped from map pixels back to the original image through the inverse of the crop transform.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/grasp/post_process.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::grasp {

struct PeakOptions {
  int min_distance = 20;       ///< peaks closer than this (Chebyshev) to a higher one are dropped
  double threshold = 0.2;      ///< a peak's value must exceed it
  int max_peaks = 1;           ///< at most this many, highest first; <= 0 means all
  bool exclude_border = true;  ///< no peaks within min_distance of the border
};

/// peak_local_max(image, min_distance, threshold_abs=threshold, num_peaks=max_peaks) of
/// scikit-image >= 0.18: pixels equal to the maximum of their (2 min_distance + 1)^2 window and
/// above the threshold, sorted by value (ties in row-major order), then greedily thinned so no two
/// are closer than min_distance. `image` is CV_32FC1. Returns (x = column, y = row) points.
std::vector<cv::Point> find_peaks(const cv::Mat& image, const PeakOptions& options = {});

/// A detected grasp and the Q value at its centre.
struct DetectedGrasp {
  Grasp grasp;
  double quality = 0.0;
};

/// The grasps at the peaks of maps.quality, best first, in the coordinates of the image that
/// `to_maps` (source pixels -> map pixels, a similarity) was applied to; identity by default.
std::vector<DetectedGrasp> detect_grasps(const DetectionMaps& maps, const PeakOptions& options = {},
                                         const cv::Matx23d& to_maps = cv::Matx23d(1, 0, 0, 0, 1,
                                                                                  0));

}  // namespace vqgrasp::grasp
