// 2-D affine helpers.
#include "vqgrasp/grasp/affine.hpp"

#include <cmath>

namespace vqgrasp::grasp {
namespace {
double snap(double v) {
  const double r = std::round(v);
  return std::abs(v - r) < 1e-12 ? r : v;
}
}  // namespace

cv::Point2d apply_affine(const cv::Matx23d& a, const cv::Point2d& p) {
  return {a(0, 0) * p.x + a(0, 1) * p.y + a(0, 2), a(1, 0) * p.x + a(1, 1) * p.y + a(1, 2)};
}

cv::Matx23d rotation_about(double angle, const cv::Point2d& pivot) {
  const double c = snap(std::cos(angle)), s = snap(std::sin(angle));
  // With y pointing down, counter-clockwise on screen turns (1, 0) towards (0, -1).
  return {c, s, pivot.x - c * pivot.x - s * pivot.y, -s, c, pivot.y + s * pivot.x - c * pivot.y};
}

cv::Matx23d compose(const cv::Matx23d& a, const cv::Matx23d& b) {
  return {a(0, 0) * b(0, 0) + a(0, 1) * b(1, 0),
          a(0, 0) * b(0, 1) + a(0, 1) * b(1, 1),
          a(0, 0) * b(0, 2) + a(0, 1) * b(1, 2) + a(0, 2),
          a(1, 0) * b(0, 0) + a(1, 1) * b(1, 0),
          a(1, 0) * b(0, 1) + a(1, 1) * b(1, 1),
          a(1, 0) * b(0, 2) + a(1, 1) * b(1, 2) + a(1, 2)};
}

}  // namespace vqgrasp::grasp
