// Drawing the Q / angle / width maps and turning them into network targets.
#include "vqgrasp/grasp/target_maps.hpp"

#include <algorithm>
#include <cmath>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {

TargetMaps draw_targets(const std::vector<GraspRectangle>& positives, const cv::Size& size) {
  TargetMaps maps{cv::Mat::zeros(size, CV_32FC1), cv::Mat::zeros(size, CV_32FC1),
                  cv::Mat::zeros(size, CV_32FC1)};
  for (const GraspRectangle& rectangle : positives) {
    const auto angle = static_cast<float>(rectangle.angle());
    const auto opening = static_cast<float>(rectangle.opening());
    for (const cv::Point& p : pixels_inside(rectangle.middle_third(), size)) {
      maps.quality.at<float>(p) = 1.0f;
      maps.angle.at<float>(p) = angle;
      maps.width.at<float>(p) = opening;
    }
  }
  return maps;
}

NetworkMaps<cv::Mat> network_targets(const TargetMaps& maps, double width_scale) {
  if (!(width_scale > 0)) throw ValueError("network_targets: width_scale must be positive");
  NetworkMaps<cv::Mat> t{maps.quality.clone(), cv::Mat(maps.angle.size(), CV_32FC1),
                         cv::Mat(maps.angle.size(), CV_32FC1),
                         cv::Mat(maps.width.size(), CV_32FC1)};
  const auto scale = static_cast<float>(1.0 / width_scale);
  for (int y = 0; y < maps.angle.rows; ++y) {
    const float* a = maps.angle.ptr<float>(y);
    const float* w = maps.width.ptr<float>(y);
    float* c = t.cos2.ptr<float>(y);
    float* s = t.sin2.ptr<float>(y);
    float* o = t.width.ptr<float>(y);
    for (int x = 0; x < maps.angle.cols; ++x) {
      c[x] = std::cos(2 * a[x]);
      s[x] = std::sin(2 * a[x]);
      o[x] = std::clamp(w[x] * scale, 0.0f, 1.0f);
    }
  }
  return t;
}

}  // namespace vqgrasp::grasp
