// Medians of the depth image over parts of a grasp rectangle.
#include "vqgrasp/robot/grasp_depth.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::robot {
namespace {

void require_depth(const cv::Mat& depth) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw ValueError("grasp depth: the depth image must be a non-empty CV_32FC1 image (metres)");
}

}  // namespace

std::optional<DepthReading> median_depth(const cv::Mat& depth,
                                         const grasp::GraspRectangle& region) {
  require_depth(depth);
  std::vector<float> values;
  for (const cv::Point& p : grasp::pixels_inside(region, depth.size())) {
    const float d = depth.at<float>(p);
    if (std::isfinite(d) && d > 0.0f) values.push_back(d);
  }
  if (values.empty()) return std::nullopt;
  const std::size_t half = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(half),
                   values.end());
  double median = values[half];
  if (values.size() % 2 == 0)
    median = (median + *std::max_element(values.begin(),
                                         values.begin() + static_cast<std::ptrdiff_t>(half))) /
             2;
  return DepthReading{median, static_cast<int>(values.size())};
}

std::optional<DepthReading> centre_depth(const cv::Mat& depth, const grasp::Grasp& grasp) {
  return median_depth(depth, grasp.as_rectangle().middle_third());
}

std::optional<DepthReading> jaw_depth(const cv::Mat& depth, const grasp::Grasp& grasp) {
  // The closing axis in image coordinates (the angle is counter-clockwise on screen).
  const cv::Point2d axis(std::cos(grasp.angle), -std::sin(grasp.angle));
  const double strip = grasp.opening / 6;
  std::optional<DepthReading> deeper;
  for (double side : {-1.0, 1.0}) {
    const grasp::Grasp jaw{grasp.centre + side * (grasp.opening - strip) / 2 * axis, grasp.angle,
                           strip, grasp.jaw};
    const std::optional<DepthReading> r = median_depth(depth, jaw.as_rectangle());
    if (r && (!deeper || r->depth_m > deeper->depth_m)) deeper = r;
  }
  return deeper;
}

}  // namespace vqgrasp::robot
