// Peak finding on the Q map and the grasps read out at the peaks.
#include "vqgrasp/grasp/detect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/grasp/affine.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {

std::vector<cv::Point> find_peaks(const cv::Mat& image, const PeakOptions& options) {
  if (image.type() != CV_32FC1) throw ValueError("find_peaks: the image must be CV_32FC1");
  if (options.min_distance < 1) throw ValueError("find_peaks: min_distance must be at least 1");
  const int d = options.min_distance;
  cv::Mat window_max;
  cv::dilate(image, window_max, cv::getStructuringElement(cv::MORPH_RECT, {2 * d + 1, 2 * d + 1}));
  const int border = options.exclude_border ? d : 0;
  std::vector<cv::Point> candidates;
  for (int y = border; y < image.rows - border; ++y)
    for (int x = border; x < image.cols - border; ++x) {
      const float v = image.at<float>(y, x);
      if (v == window_max.at<float>(y, x) && v > options.threshold) candidates.emplace_back(x, y);
    }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const cv::Point& a, const cv::Point& b) {
                     return image.at<float>(a) > image.at<float>(b);
                   });
  std::vector<cv::Point> peaks;
  for (const cv::Point& c : candidates) {
    const bool too_close = std::any_of(peaks.begin(), peaks.end(), [&](const cv::Point& p) {
      return std::max(std::abs(p.x - c.x), std::abs(p.y - c.y)) < d;
    });
    if (too_close) continue;
    peaks.push_back(c);
    if (options.max_peaks > 0 && static_cast<int>(peaks.size()) >= options.max_peaks) break;
  }
  return peaks;
}

std::vector<DetectedGrasp> detect_grasps(const DetectionMaps& maps, const PeakOptions& options,
                                         const cv::Matx23d& to_maps) {
  cv::Matx23d to_source;
  cv::invertAffineTransform(to_maps, to_source);
  // A similarity: lengths scale by sqrt|det|, angles turn by the image of the x axis.
  const double scale =
      std::sqrt(std::abs(to_source(0, 0) * to_source(1, 1) - to_source(0, 1) * to_source(1, 0)));
  const double turn = std::atan2(-to_source(1, 0), to_source(0, 0));
  std::vector<DetectedGrasp> grasps;
  for (const cv::Point& p : find_peaks(maps.quality, options)) {
    const double opening = maps.width.at<float>(p) * scale;
    const Grasp g{apply_affine(to_source, cv::Point2d(p)),
                  fold_angle(maps.angle.at<float>(p) + turn), opening, opening / 2};
    grasps.push_back({g, maps.quality.at<float>(p)});
  }
  return grasps;
}

}  // namespace vqgrasp::grasp
