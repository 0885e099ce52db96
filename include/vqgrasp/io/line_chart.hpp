// Line charts as images (loss curves, accuracy against the labelled ratio), drawn with OpenCV:
// axes with rounded tick values, one coloured polyline with markers per series (or markers alone),
// optional error bars, and a legend.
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
};

/// The chart as a BGR image. Throws ValueError when a series' x and y (or its error bars) differ
/// in length or a log axis meets a value <= 0.
cv::Mat draw_line_chart(const std::vector<Series>& series, const ChartOptions& options);

/// Draws and writes a PNG; FileError naming the path when it cannot be written.
void save_line_chart(const std::filesystem::path& path, const std::vector<Series>& series,
                     const ChartOptions& options);

}  // namespace vqgrasp::io
