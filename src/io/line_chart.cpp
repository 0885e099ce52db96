// Drawing line charts with OpenCV primitives.
#include "vqgrasp/io/line_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {
namespace {
const cv::Scalar kColours[] = {{200, 80, 30}, {40, 140, 230}, {60, 170, 60},
                               {40, 40, 200}, {160, 60, 160}, {20, 160, 180}};

// About five "nice" tick values (1, 2 or 5 times a power of ten) covering [low, high].
std::vector<double> ticks(double low, double high) {
  const double span = high - low;
  const double raw = span / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  std::vector<double> out;
  for (double t = std::ceil(low / step) * step; t <= high + 1e-9 * span; t += step)
    out.push_back(t);
  return out;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v + 0.0);  // + 0.0: a tick at -0 reads "0"
  return text;
}
}  // namespace

cv::Mat draw_line_chart(const std::vector<Series>& series, const ChartOptions& options) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  auto ty = [&](double y) { return options.log_y ? std::log10(y) : y; };
  for (const Series& s : series) {
    if (s.x.size() != s.y.size())
      throw ValueError("line chart: series '" + s.label + "' has " + std::to_string(s.x.size()) +
                       " x values and " + std::to_string(s.y.size()) + " y values");
    const bool bars = !s.y_low.empty() || !s.y_high.empty();
    if (bars && (s.y_low.size() != s.y.size() || s.y_high.size() != s.y.size()))
      throw ValueError("line chart: series '" + s.label + "' needs one error bar per point");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      for (const double y : {s.y[i], bars ? s.y_low[i] : s.y[i], bars ? s.y_high[i] : s.y[i]}) {
        if (options.log_y && !(y > 0))
          throw ValueError("line chart: series '" + s.label + "' has a value <= 0 on a log axis");
        y_min = std::min(y_min, ty(y));
        y_max = std::max(y_max, ty(y));
      }
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
    }
  }
  if (!std::isfinite(x_min)) x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  if (x_max - x_min < 1e-12) x_min -= 0.5, x_max += 0.5;
  if (y_max - y_min < 1e-12) y_min -= 0.5, y_max += 0.5;
  const double pad = 0.05 * (y_max - y_min);
  y_min -= pad;
  y_max += pad;

  cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = 40, bottom = 60;
  const cv::Rect plot(left, top, options.width - left - right, options.height - top - bottom);
  auto px = [&](double x) {
    return plot.x + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * plot.width));
  };
  auto py = [&](double y) {
    return plot.y + plot.height -
           static_cast<int>(std::lround((y - y_min) / (y_max - y_min) * plot.height));
  };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double t : ticks(y_min, y_max)) {
    cv::line(image, {plot.x, py(t)}, {plot.x + plot.width, py(t)}, {230, 230, 230}, 1);
    cv::putText(image, number(options.log_y ? std::pow(10.0, t) : t), {5, py(t) + 4}, font, 0.4,
                {60, 60, 60}, 1, cv::LINE_AA);
  }
  for (double t : ticks(x_min, x_max)) {
    cv::line(image, {px(t), plot.y + plot.height}, {px(t), plot.y + plot.height + 5}, {0, 0, 0});
    cv::putText(image, number(t), {px(t) - 10, plot.y + plot.height + 20}, font, 0.4, {60, 60, 60},
                1, cv::LINE_AA);
  }
  cv::rectangle(image, plot, {0, 0, 0}, 1);
  cv::putText(image, options.title, {left, 25}, font, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(image, options.x_label, {plot.x + plot.width / 2 - 40, options.height - 15}, font,
              0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(image, options.y_label, {5, top - 8}, font, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const cv::Scalar colour = kColours[k % std::size(kColours)];
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < series[k].x.size(); ++i)
      points.emplace_back(px(series[k].x[i]), py(ty(series[k].y[i])));
    const Series& s = series[k];
    for (std::size_t i = 0; i < s.y_low.size() && i < points.size(); ++i) {
      const int x = points[i].x, low = py(ty(s.y_low[i])), high = py(ty(s.y_high[i]));
      cv::line(image, {x, low}, {x, high}, colour, 1, cv::LINE_AA);
      cv::line(image, {x - 4, low}, {x + 4, low}, colour, 1, cv::LINE_AA);
      cv::line(image, {x - 4, high}, {x + 4, high}, colour, 1, cv::LINE_AA);
    }
    if (s.markers_only) {
      for (const cv::Point& p : points) cv::rectangle(image, {p.x - 5, p.y - 5, 11, 11}, colour, 2);
    } else {
      if (points.size() > 1) cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
      for (const cv::Point& p : points) cv::circle(image, p, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    const int ly = plot.y + 18 + 20 * static_cast<int>(k);
    if (s.markers_only)
      cv::rectangle(image, {plot.x + plot.width - 142, ly - 9, 11, 11}, colour, 2);
    else
      cv::line(image, {plot.x + plot.width - 150, ly - 4}, {plot.x + plot.width - 125, ly - 4},
               colour, 2);
    cv::putText(image, series[k].label, {plot.x + plot.width - 118, ly}, font, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  return image;
}

void save_line_chart(const std::filesystem::path& path, const std::vector<Series>& series,
                     const ChartOptions& options) {
  write_png(path, draw_line_chart(series, options));
}

}  // namespace vqgrasp::io
