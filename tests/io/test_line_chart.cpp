// The line charts every run and sweep writes (loss.png's two panels, table1.png) are laid out so
// that no text overlaps another text or the plot, and every text lies inside the image: the
// title and the y-axis label of loss.png's panels used to share the top row.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vqgrasp/io/line_chart.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {
namespace {
Series line(const std::string& label, std::vector<double> x, std::vector<double> y) {
  Series s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

// Every pair of text boxes is disjoint, no text box meets the plot, all lie inside the image.
void expect_clean_layout(const std::vector<Series>& series, const ChartOptions& options) {
  ChartLayout layout;
  const cv::Mat image = draw_line_chart(series, options, &layout);
  ASSERT_EQ(image.cols, options.width);
  ASSERT_EQ(image.rows, options.height);
  const cv::Rect whole(0, 0, image.cols, image.rows);
  ASSERT_GE(layout.texts.size(), 4u) << options.title;
  for (std::size_t i = 0; i < layout.texts.size(); ++i) {
    const cv::Rect& a = layout.texts[i];
    EXPECT_EQ((a & whole), a) << options.title << ": text " << i << " leaves the image";
    EXPECT_TRUE((a & layout.plot).empty()) << options.title << ": text " << i << " is on the plot";
    for (std::size_t j = i + 1; j < layout.texts.size(); ++j)
      EXPECT_TRUE((a & layout.texts[j]).empty())
          << options.title << ": texts " << i << " and " << j << " overlap";
  }
}
}  // namespace

TEST(LineChart, LossChartPanelsHaveNoOverlappingText) {
  // loss.png: the loss panel (log y axis, two phases) and the validation panel (error bars).
  std::vector<double> epochs, loss, pretrain;
  for (int e = 1; e <= 40; ++e) {
    epochs.push_back(e);
    loss.push_back(0.3 / e + 0.03);
    pretrain.push_back(1.5 / e + 0.07);
  }
  expect_clean_layout(
      {line("phase 1: VQ-VAE", epochs, pretrain), line("phase 2: grasp", epochs, loss)},
      {"rggcnn2 training loss (labelled ratio 0.30)", "epoch", "mean loss (log)", 800, 500, true});
  Series accuracy = line("validation accuracy (95% CI)", epochs, std::vector<double>(40, 50.0));
  accuracy.y_low.assign(40, 20.0);
  accuracy.y_high.assign(40, 80.0);
  expect_clean_layout({accuracy}, {"phase 2: Cornell metric on the validation images", "epoch",
                                   "accuracy (%)", 800, 400});
}

TEST(LineChart, SweepChartAndALongTitleHaveNoOverlappingText) {
  std::vector<Series> series;
  for (const std::string model : {"ggcnn2", "rggcnn2", "rggcnn", "ggcnn"})
    series.push_back(line(model, {0.1, 0.3, 0.5, 1.0}, {40, 55, 60, 70}));
  Series paper = line("rggcnn2 (paper)", {0.1, 0.3, 0.5, 0.7, 0.9}, {83.1, 94.4, 92.1, 95.5, 95.5});
  paper.markers_only = true;
  series.push_back(paper);
  expect_clean_layout(series, {"Cornell accuracy against the labelled ratio (95% Wilson CI)",
                               "labelled ratio", "accuracy (%)", 800, 500});
  expect_clean_layout(series, {std::string(120, 'W'), "labelled ratio", "accuracy (%)", 800, 500});
}

TEST(LineChart, MismatchedSeriesAreRefused) {
  EXPECT_THROW(draw_line_chart({line("bad", {1, 2}, {1})}, {"t", "x", "y"}), ValueError);
  EXPECT_THROW(draw_line_chart({line("neg", {1, 2}, {1, -1})}, {"t", "x", "y", 800, 500, true}),
               ValueError);
}

}  // namespace vqgrasp::io
