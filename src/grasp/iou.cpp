// Exact (convex clipping) and rasterised (pixel counting) IoU of grasp rectangles.
#include "vqgrasp/grasp/iou.hpp"

#include <algorithm>
#include <cmath>

namespace vqgrasp::grasp {
namespace {

double cross(const cv::Point2d& a, const cv::Point2d& b) {
  return a.x * b.y - a.y * b.x;
}

// The polygon's vertices in counter-clockwise order (positive signed area).
std::vector<cv::Point2d> counter_clockwise(std::vector<cv::Point2d> polygon) {
  if (signed_area(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

}  // namespace

double signed_area(const std::vector<cv::Point2d>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i)
    twice += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  return twice / 2;
}

std::vector<cv::Point2d> clip_convex(const std::vector<cv::Point2d>& subject,
                                     const std::vector<cv::Point2d>& clip) {
  const std::vector<cv::Point2d> window = counter_clockwise(clip);
  std::vector<cv::Point2d> out = subject;
  for (std::size_t e = 0; e < window.size() && !out.empty(); ++e) {
    const cv::Point2d a = window[e], b = window[(e + 1) % window.size()];
    const cv::Point2d edge = b - a;
    // Inside means on the left of a -> b (or on it).
    auto side = [&](const cv::Point2d& p) { return cross(edge, p - a); };
    std::vector<cv::Point2d> in = std::move(out);
    out.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const cv::Point2d p = in[i], q = in[(i + 1) % in.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return out;
}

double iou_exact(const GraspRectangle& a, const GraspRectangle& b) {
  const double inter = std::abs(signed_area(clip_convex(a.polygon(), b.polygon())));
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

double iou_rasterised(const GraspRectangle& a, const GraspRectangle& b) {
  // Shift both by the same whole number of pixels so the union's box starts at (0, 0).
  const cv::Rect2d box = a.bounding_box() | b.bounding_box();
  const cv::Point2d origin(std::floor(box.x), std::floor(box.y));
  const cv::Size size(static_cast<int>(std::floor(box.x + box.width) - origin.x) + 1,
                      static_cast<int>(std::floor(box.y + box.height) - origin.y) + 1);
  cv::Mat canvas(size, CV_8UC1, cv::Scalar(0));
  for (const cv::Point& p : pixels_inside(a.translated(-origin), size)) canvas.at<uchar>(p) |= 1;
  for (const cv::Point& p : pixels_inside(b.translated(-origin), size)) canvas.at<uchar>(p) |= 2;
  const int uni = cv::countNonZero(canvas);
  const int inter = cv::countNonZero(canvas == 3);
  return uni > 0 ? static_cast<double>(inter) / uni : 0.0;
}

double iou(const GraspRectangle& a, const GraspRectangle& b, IouMethod method) {
  return method == IouMethod::kExact ? iou_exact(a, b) : iou_rasterised(a, b);
}

}  // namespace vqgrasp::grasp
