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

cv::Mat draw_line_chart(const std::vector<Series>& series, const ChartOptions& options,
                        ChartLayout* layout) {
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
  if (options.x_low < options.x_high) x_min = options.x_low, x_max = options.x_high;
  if (x_max - x_min < 1e-12) x_min -= 0.5, x_max += 0.5;
  if (y_max - y_min < 1e-12) y_min -= 0.5, y_max += 0.5;
  const double pad = 0.05 * (y_max - y_min);
  y_min -= pad;
  y_max += pad;

  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double tick_scale = 0.4, label_scale = 0.45, legend_scale = 0.45;
  const cv::Scalar grey(60, 60, 60), black(0, 0, 0);
  const auto text_size = [&](const std::string& text, double scale) {
    int baseline = 0;
    cv::Size size = cv::getTextSize(text, font, scale, 1, &baseline);
    size.height += baseline;
    return size;
  };
  ChartLayout placed;
  // Draws `text` with its box's top-left corner at `corner` and records the box.
  cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto put = [&](const std::string& text, cv::Point corner, double scale,
                       const cv::Scalar& colour) {
    if (text.empty()) return;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, font, scale, 1, &baseline);
    cv::putText(image, text, {corner.x, corner.y + size.height}, font, scale, colour, 1,
                cv::LINE_AA);
    placed.texts.emplace_back(corner.x, corner.y, size.width, size.height + baseline);
  };

  // The margins, from the texts they hold.
  const std::vector<double> y_ticks = ticks(y_min, y_max), x_ticks = ticks(x_min, x_max);
  std::vector<std::string> y_tick_text;
  int widest_tick = 0;
  for (double t : y_ticks) {
    y_tick_text.push_back(number(options.log_y ? std::pow(10.0, t) : t));
    widest_tick = std::max(widest_tick, text_size(y_tick_text.back(), tick_scale).width);
  }
  int legend_width = 0;
  const int legend_row = text_size("Ag", legend_scale).height + 8;
  for (const Series& s : series)
    legend_width = std::max(legend_width, 34 + text_size(s.label, legend_scale).width);
  // A title too wide for the image is drawn smaller, down to half size, then cut short.
  double title_scale = 0.6;
  std::string title = options.title;
  while (title_scale > 0.3 && text_size(title, title_scale).width > options.width - 16)
    title_scale -= 0.05;
  while (title.size() > 3 && text_size(title, title_scale).width > options.width - 16)
    title = title.substr(0, title.size() - 4) + "...";
  const int gap = 8;
  const int title_height = title.empty() ? 0 : text_size(title, title_scale).height;
  const int y_label_height = text_size(options.y_label, label_scale).height;
  const int tick_height = text_size("0", tick_scale).height;
  const int top = gap + title_height + gap + y_label_height + gap;
  const int left = std::max(gap + widest_tick + 10, options.min_left);
  const int right =
      std::max(legend_width > 0 ? legend_width + 2 * gap : gap + 10, options.min_right);
  const int bottom = 10 + tick_height + gap + text_size(options.x_label, label_scale).height + gap;
  const cv::Rect plot(left, top, std::max(options.width - left - right, 10),
                      std::max(options.height - top - bottom, 10));
  placed.plot = plot;
  auto px = [&](double x) {
    return plot.x + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * plot.width));
  };
  auto py = [&](double y) {
    return plot.y + plot.height -
           static_cast<int>(std::lround((y - y_min) / (y_max - y_min) * plot.height));
  };

  // Axes, ticks and texts.
  for (std::size_t i = 0; i < y_ticks.size(); ++i) {
    const int y = py(y_ticks[i]);
    cv::line(image, {plot.x, y}, {plot.x + plot.width, y}, {230, 230, 230}, 1);
    const cv::Size size = text_size(y_tick_text[i], tick_scale);
    put(y_tick_text[i], {plot.x - 6 - size.width, y - size.height / 2}, tick_scale, grey);
  }
  int last_x_text_end = -1;  // x tick labels that would touch the previous one are left out
  for (double t : x_ticks) {
    const int x = px(t);
    cv::line(image, {x, plot.y + plot.height}, {x, plot.y + plot.height + 5}, black);
    const std::string text = number(t);
    const cv::Size size = text_size(text, tick_scale);
    const int start = std::max(0, std::min(x - size.width / 2, options.width - size.width));
    if (start <= last_x_text_end + 4) continue;
    put(text, {start, plot.y + plot.height + 10}, tick_scale, grey);
    last_x_text_end = start + size.width;
  }
  cv::rectangle(image, plot, black, 1);
  put(title, {gap, gap}, title_scale, black);
  put(options.y_label, {gap, gap + title_height + gap}, label_scale, black);
  const cv::Size x_label = text_size(options.x_label, label_scale);
  put(options.x_label,
      {std::max(plot.x + plot.width / 2 - x_label.width / 2, 0),
       plot.y + plot.height + 10 + tick_height + gap},
      label_scale, black);

  // The series, then the legend right of the plot.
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
    const int lx = plot.x + plot.width + gap, ly = plot.y + legend_row * static_cast<int>(k);
    const int mid = ly + legend_row / 2 - 4;
    if (s.markers_only)
      cv::rectangle(image, {lx + 7, mid - 5, 11, 11}, colour, 2);
    else
      cv::line(image, {lx, mid}, {lx + 25, mid}, colour, 2);
    put(s.label, {lx + 34, mid - text_size(s.label, legend_scale).height / 2}, legend_scale, black);
  }
  if (layout) *layout = placed;
  return image;
}

void save_line_chart(const std::filesystem::path& path, const std::vector<Series>& series,
                     const ChartOptions& options) {
  write_png(path, draw_line_chart(series, options));
}

}  // namespace vqgrasp::io
