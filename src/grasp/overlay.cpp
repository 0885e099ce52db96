// Drawing grasps and heat maps.
#include "vqgrasp/grasp/overlay.hpp"

#include <opencv2/imgproc.hpp>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::grasp {
namespace {

void draw_rectangle(cv::Mat& image, const GraspRectangle& r, const cv::Scalar& colour,
                    int thickness) {
  auto pixel = [&](int i) {
    return cv::Point(cvRound(r.corner(i).x * 16), cvRound(r.corner(i).y * 16));
  };
  // Edges 0-1 and 2-3 run along the opening; 1-2 and 3-0 are where the fingers sit.
  for (int i = 0; i < 4; ++i) {
    const bool finger = i % 2 == 1;
    cv::line(image, pixel(i), pixel((i + 1) % 4), finger ? colour : colour * 0.6,
             finger ? thickness + 1 : thickness, cv::LINE_AA, 4);
  }
}

}  // namespace

cv::Mat draw_grasps(const cv::Mat& bgr, const std::vector<GraspRectangle>& truths,
                    const std::vector<GraspRectangle>& predictions) {
  if (bgr.type() != CV_8UC3) throw ValueError("draw_grasps: the image must be CV_8UC3");
  cv::Mat out = bgr.clone();
  for (const GraspRectangle& t : truths) draw_rectangle(out, t, {0, 200, 0}, 1);
  for (std::size_t i = predictions.size(); i-- > 0;)
    draw_rectangle(out, predictions[i], i == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 128, 255),
                   i == 0 ? 2 : 1);
  return out;
}

cv::Mat heat_map(const cv::Mat& map, double low, double high, int colormap, const char* title) {
  cv::Mat scaled;
  map.convertTo(scaled, CV_8U, 255.0 / (high - low), -low * 255.0 / (high - low));
  cv::Mat out;
  cv::applyColorMap(scaled, out, colormap);
  cv::putText(out, title, {4, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
  return out;
}

cv::Mat overlay_panel(const cv::Mat& bgr, const std::vector<GraspRectangle>& truths,
                      const std::vector<GraspRectangle>& predictions, const DetectionMaps& maps) {
  cv::Mat panel = draw_grasps(bgr, truths, predictions);
  if (maps.quality.empty()) return panel;
  const cv::Mat tiles[] = {heat_map(maps.quality, 0, 1, cv::COLORMAP_JET, "Q"),
                           heat_map(maps.angle, -kPi / 2, kPi / 2, cv::COLORMAP_HSV, "angle"),
                           heat_map(maps.width, 0, 150, cv::COLORMAP_JET, "width")};
  for (const cv::Mat& tile : tiles) {
    cv::Mat resized;
    const int side = panel.rows;
    cv::resize(tile, resized, {side * tile.cols / tile.rows, side}, 0, 0, cv::INTER_NEAREST);
    cv::hconcat(panel, resized, panel);
  }
  return panel;
}

}  // namespace vqgrasp::grasp
