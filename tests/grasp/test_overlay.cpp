// The overlay panel a person reads: the image with its rectangles, then the Q, angle and width
// maps, each above a colour bar that runs from the scale's low end (left) to its high end and is
// labelled with values; the image has a white strip of the same height below it.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {
namespace {
cv::Vec3b colour_of(int level, int colormap) {
  cv::Mat one(1, 1, CV_8U, cv::Scalar(level)), out;
  cv::applyColorMap(one, out, colormap);
  return out.at<cv::Vec3b>(0, 0);
}

// Dark pixels (text) in the rows below the bar's ramp.
int dark_pixels(const cv::Mat& strip) {
  int dark = 0;
  for (int y = 0; y < strip.rows; ++y)
    for (int x = 0; x < strip.cols; ++x) dark += strip.at<cv::Vec3b>(y, x)[1] < 128;
  return dark;
}
}  // namespace

TEST(Overlay, EveryMapHasAColourBarWithItsScale) {
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  DetectionMaps maps{cv::Mat(300, 300, CV_32F, cv::Scalar(0.5f)),
                     cv::Mat(300, 300, CV_32F, cv::Scalar(0.0f)),
                     cv::Mat(300, 300, CV_32F, cv::Scalar(40.0f))};
  const cv::Mat panel = overlay_panel(image, {}, {}, maps);
  const cv::Mat bar = colour_bar(480, 0, 1, cv::COLORMAP_JET, 1, "");
  ASSERT_EQ(panel.rows, 480 + bar.rows);
  ASSERT_EQ(panel.cols, 640 + 3 * 480);
  // Below the image: white.
  const cv::Mat strip = panel(cv::Rect(0, 480, 640, bar.rows));
  EXPECT_EQ(cv::countNonZero(strip.reshape(1) != 255), 0);
  // Under each map: the ramp from the low end's colour to the high end's, then labels.
  const int colormaps[] = {cv::COLORMAP_JET, cv::COLORMAP_HSV, cv::COLORMAP_JET};
  for (int k = 0; k < 3; ++k) {
    const int left = 640 + 480 * k, ramp_row = 480 + 6;
    EXPECT_EQ(panel.at<cv::Vec3b>(ramp_row, left), colour_of(0, colormaps[k])) << k;
    EXPECT_EQ(panel.at<cv::Vec3b>(ramp_row, left + 479), colour_of(255, colormaps[k])) << k;
    EXPECT_GT(dark_pixels(panel(cv::Rect(left, 480 + 16, 480, bar.rows - 16))), 50) << k;
  }
  // The map itself keeps its colours: Q 0.5 is level 127.5 of the jet map, rounded up.
  EXPECT_EQ(panel.at<cv::Vec3b>(240, 640 + 240), colour_of(128, cv::COLORMAP_JET));
}

TEST(Overlay, ColourBarLabelsTheEndsAndTheMiddleInItsUnit) {
  // The same bar with and without a unit differs only where the last label stands.
  const cv::Mat with = colour_bar(300, 0, 150, cv::COLORMAP_JET, 1, "px");
  const cv::Mat without = colour_bar(300, 0, 150, cv::COLORMAP_JET, 1, "");
  cv::Mat differs;
  cv::compare(with, without, differs, cv::CMP_NE);
  cv::Mat any;
  cv::reduce(differs.reshape(1, with.rows), any, 0, cv::REDUCE_MAX);
  int first = -1;
  for (int x = 0; x < any.cols && first < 0; ++x)
    if (any.at<unsigned char>(0, x)) first = x / 3;
  EXPECT_GT(first, 200);  // only the right-hand label changed
  EXPECT_THROW(colour_bar(1, 0, 1, cv::COLORMAP_JET, 1, ""), ValueError);
}

}  // namespace vqgrasp::grasp
