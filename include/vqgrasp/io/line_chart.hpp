// Line charts as images (loss curves, accuracy against the labelled ratio), drawn with OpenCV:
// axes with rounded tick values, one coloured polyline with markers per series (or markers alone),
// optional error bars, and a legend. Every text is measured before it is placed: the title and
// the y-axis label each have a row of their own above the plot, the tick labels a margin as wide
// as the widest of them, and the legend a column right of the plot, so no text overlaps another,
// the plot or the image's edge (a title too wide for the image is drawn smaller).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace vqgrasp::io {

struct Series {
  std::string label;
  std::vector<double> x, y;  ///< same length
  /// Error bars: empty, or one low and one high value per point.
  std::vector<double> y_low, y_high;
  bool markers_only = false;  ///< points (hollow squares) without a connecting line
};

struct ChartOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 800;
  int height = 500;
  bool log_y = false;  ///< a logarithmic y axis (values must be positive)
  /// The x axis' range; when low >= high (the default), the data's.
  double x_low = 0, x_high = 0;
  /// The plot's left and right margins (tick labels, legend) at least this wide, so that charts
  /// stacked in one image line their plots up.
  int min_left = 0, min_right = 0;
};

/// Where the chart put its parts: the plot area and the box of every text it drew.
struct ChartLayout {
  cv::Rect plot;
  std::vector<cv::Rect> texts;  ///< title, axis labels, tick labels, legend entries
};

/// The chart as a BGR image. Throws ValueError when a series' x and y (or its error bars) differ
/// in length or a log axis meets a value <= 0. With `layout`, also where each part went.
cv::Mat draw_line_chart(const std::vector<Series>& series, const ChartOptions& options,
                        ChartLayout* layout = nullptr);

/// Draws and writes a PNG; FileError naming the path when it cannot be written.
void save_line_chart(const std::filesystem::path& path, const std::vector<Series>& series,
                     const ChartOptions& options);

}  // namespace vqgrasp::io
