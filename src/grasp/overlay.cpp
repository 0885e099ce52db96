// Drawing grasps and heat maps.
#include "vqgrasp/grasp/overlay.hpp"

#include <algorithm>
#include <cstdio>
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

cv::Mat colour_bar(int width, double low, double high, int colormap, double scale,
                   const std::string& unit) {
  if (width < 2) throw ValueError("colour_bar: the width must be at least 2 pixels");
  const int bar_height = 12, height = kColourBarHeight;
  cv::Mat ramp(1, width, CV_8U);
  for (int x = 0; x < width; ++x)
    ramp.at<unsigned char>(0, x) = cv::saturate_cast<unsigned char>(255.0 * x / (width - 1));
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, colormap);
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::resize(colours, out(cv::Rect(0, 2, width, bar_height)), {width, bar_height}, 0, 0,
             cv::INTER_NEAREST);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double text_scale = 0.4;
  const double values[] = {low, (low + high) / 2, high};
  for (int i = 0; i < 3; ++i) {
    char text[48];
    std::snprintf(text, sizeof text, "%g%s%s", values[i] * scale + 0.0, i == 2 ? " " : "",
                  i == 2 ? unit.c_str() : "");
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, font, text_scale, 1, &baseline);
    const int x = i == 0 ? 8 : i == 1 ? (width - size.width) / 2 : width - size.width - 8;
    cv::putText(out, text, {std::max(x, 0), bar_height + 6 + size.height}, font, text_scale,
                {40, 40, 40}, 1, cv::LINE_AA);
  }
  return out;
}

cv::Mat overlay_panel(const cv::Mat& bgr, const std::vector<GraspRectangle>& truths,
                      const std::vector<GraspRectangle>& predictions, const DetectionMaps& maps) {
  cv::Mat panel = draw_grasps(bgr, truths, predictions);
  if (maps.quality.empty()) return panel;
  struct Tile {
    const cv::Mat& map;
    double low, high;
    int colormap;
    const char* title;
    double scale;
    const char* unit;
  };
  const Tile tiles[] = {
      {maps.quality, 0, 1, cv::COLORMAP_JET, "Q", 1, ""},
      {maps.angle, -kPi / 2, kPi / 2, cv::COLORMAP_HSV, "angle", 180 / kPi, "deg"},
      {maps.width, 0, 150, cv::COLORMAP_JET, "width", 1, "px"}};
  const int side = panel.rows;
  cv::Mat strip;  // below the image: white, as tall as the colour bars
  for (const Tile& t : tiles) {
    const cv::Mat tile = heat_map(t.map, t.low, t.high, t.colormap, t.title);
    cv::Mat resized;
    cv::resize(tile, resized, {side * tile.cols / tile.rows, side}, 0, 0, cv::INTER_NEAREST);
    const cv::Mat bar = colour_bar(resized.cols, t.low, t.high, t.colormap, t.scale, t.unit);
    if (strip.empty()) strip = cv::Mat(bar.rows, panel.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::vconcat(resized, bar, resized);
    if (panel.rows == side) cv::vconcat(panel, strip, panel);
    cv::hconcat(panel, resized, panel);
  }
  return panel;
}

}  // namespace vqgrasp::grasp
