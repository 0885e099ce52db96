// Grasp rectangle geometry and the conversions between rectangles and grasps.
#include "vqgrasp/grasp/rectangle.hpp"

#include <algorithm>
#include <cmath>

#include "vqgrasp/grasp/affine.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::grasp {
namespace {

double cross(const cv::Point2d& a, const cv::Point2d& b) {
  return a.x * b.y - a.y * b.x;
}
}  // namespace

double fold_angle(double angle) {
  double r = std::fmod(angle + kPi / 2, kPi);
  if (r < 0) r += kPi;
  if (r >= kPi) r = 0.0;  // fmod of a tiny negative number plus pi rounds up to pi
  return r - kPi / 2;
}

cv::Point2d GraspRectangle::centre() const {
  cv::Point2d sum(0.0, 0.0);
  for (const cv::Point2d& c : corners_) sum += c;
  return sum * 0.25;
}

double GraspRectangle::angle() const {
  const cv::Point2d d = corners_[1] - corners_[0];
  return fold_angle(std::atan2(-d.y, d.x));
}

double GraspRectangle::opening() const {
  return cv::norm(corners_[1] - corners_[0]);
}

double GraspRectangle::jaw() const {
  return cv::norm(corners_[2] - corners_[1]);
}

double GraspRectangle::area() const {
  double twice = 0.0;
  for (std::size_t i = 0; i < 4; ++i) twice += cross(corners_[i], corners_[(i + 1) % 4]);
  return std::abs(twice) / 2;
}

cv::Rect2d GraspRectangle::bounding_box() const {
  double x0 = corners_[0].x, x1 = x0, y0 = corners_[0].y, y1 = y0;
  for (const cv::Point2d& c : corners_) {
    x0 = std::min(x0, c.x);
    x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

bool GraspRectangle::contains(const cv::Point2d& p) const {
  const cv::Rect2d box = bounding_box();
  const double eps = 1e-9 * (1.0 + box.width + box.height);
  bool any_positive = false, any_negative = false;
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Point2d edge = corners_[(i + 1) % 4] - corners_[i];
    const double side = cross(edge, p - corners_[i]) / std::max(cv::norm(edge), eps);
    any_positive = any_positive || side > eps;
    any_negative = any_negative || side < -eps;
  }
  return !(any_positive && any_negative);
}

Grasp GraspRectangle::as_grasp() const {
  return {centre(), angle(), opening(), jaw()};
}

GraspRectangle GraspRectangle::middle_third() const {
  Grasp g = as_grasp();
  g.opening /= 3;
  return g.as_rectangle();
}

GraspRectangle GraspRectangle::rotated(double angle, const cv::Point2d& pivot) const {
  return transformed(rotation_about(angle, pivot));
}

GraspRectangle GraspRectangle::scaled(double factor, const cv::Point2d& pivot) const {
  return transformed(cv::Matx23d(factor, 0, pivot.x * (1 - factor),  //
                                 0, factor, pivot.y * (1 - factor)));
}

GraspRectangle GraspRectangle::translated(const cv::Point2d& offset) const {
  return transformed(cv::Matx23d(1, 0, offset.x, 0, 1, offset.y));
}

GraspRectangle GraspRectangle::transformed(const cv::Matx23d& a) const {
  std::array<cv::Point2d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) out[i] = apply_affine(a, corners_[i]);
  return GraspRectangle(out);
}

GraspRectangle Grasp::as_rectangle() const {
  const double xo = std::cos(angle), yo = std::sin(angle);
  const double l = opening / 2, w = jaw / 2;
  const cv::Point2d& c = centre;
  return GraspRectangle({cv::Point2d(c.x - l * xo - w * yo, c.y + l * yo - w * xo),
                         cv::Point2d(c.x + l * xo - w * yo, c.y - l * yo - w * xo),
                         cv::Point2d(c.x + l * xo + w * yo, c.y - l * yo + w * xo),
                         cv::Point2d(c.x - l * xo + w * yo, c.y + l * yo + w * xo)});
}

cv::Point2d mean_centre(const std::vector<GraspRectangle>& rectangles) {
  if (rectangles.empty()) throw ValueError("mean_centre: no rectangles");
  cv::Point2d sum(0.0, 0.0);
  for (const GraspRectangle& r : rectangles) sum += r.centre();
  return sum * (1.0 / static_cast<double>(rectangles.size()));
}

GraspRectangle rounded_to_pixels(const GraspRectangle& rectangle) {
  std::array<cv::Point2d, 4> corners = rectangle.corners();
  for (cv::Point2d& c : corners) c = {std::nearbyint(c.x), std::nearbyint(c.y)};  // half to even
  return GraspRectangle(corners);
}

cv::Point2d rounded_corner_centre(const std::vector<GraspRectangle>& rectangles) {
  if (rectangles.empty()) throw ValueError("rounded_corner_centre: no rectangles");
  // Sums of whole pixels are exact; one division, as numpy's mean, so a mean that is a whole
  // number is not truncated to the one below.
  cv::Point2d sum(0.0, 0.0);
  for (const GraspRectangle& r : rectangles) {
    const GraspRectangle rounded = rounded_to_pixels(r);
    for (const cv::Point2d& c : rounded.corners()) sum += c;
  }
  const double corners = 4.0 * static_cast<double>(rectangles.size());
  return {std::trunc(sum.x / corners), std::trunc(sum.y / corners)};
}

std::vector<cv::Point> pixels_inside(const GraspRectangle& rectangle, const cv::Size& size) {
  const cv::Rect2d box = rectangle.bounding_box();
  if (!std::isfinite(box.x + box.y + box.width + box.height)) return {};  // a rectangle nowhere
  // Clamped to the image before the cast: a corner far outside it (or infinite) is no int.
  const auto clamped = [](double v, int last) {
    return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(last) + 1.0));
  };
  const int x0 = std::max(0, clamped(std::ceil(box.x), size.width - 1));
  const int y0 = std::max(0, clamped(std::ceil(box.y), size.height - 1));
  const int x1 = std::min(size.width - 1, clamped(std::floor(box.x + box.width), size.width - 1));
  const int y1 =
      std::min(size.height - 1, clamped(std::floor(box.y + box.height), size.height - 1));
  std::vector<cv::Point> pixels;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (rectangle.contains(cv::Point2d(x, y))) pixels.emplace_back(x, y);
  return pixels;
}

}  // namespace vqgrasp::grasp
