// Peak finding like scikit-image's peak_local_max and grasps read out at the peaks, mapped back
// through a crop transform.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/data/crop.hpp"
#include "vqgrasp/grasp/detect.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {
namespace {

// A blob of height h centred on (x, y), added to `image`.
void add_blob(cv::Mat& image, int x, int y, float h, double sigma = 3.0) {
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      image.at<float>(r, c) +=
          h * static_cast<float>(
                  std::exp(-((c - x) * (c - x) + (r - y) * (r - y)) / (2 * sigma * sigma)));
}

double angle_gap(double a, double b) {
  return std::abs(fold_angle(a - b));
}

cv::Mat zeros(int size) {
  return cv::Mat(size, size, CV_32FC1, cv::Scalar(0));
}

}  // namespace

TEST(FindPeaks, HighestFirstAboveTheThreshold) {
  cv::Mat q = zeros(100);
  add_blob(q, 30, 40, 0.5f);
  add_blob(q, 70, 60, 0.9f);
  add_blob(q, 50, 80, 0.15f);  // below the 0.2 threshold
  PeakOptions all;
  all.max_peaks = 0;
  const std::vector<cv::Point> peaks = find_peaks(q, all);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_EQ(peaks[0], cv::Point(70, 60));
  EXPECT_EQ(peaks[1], cv::Point(30, 40));
  EXPECT_EQ(find_peaks(q), std::vector<cv::Point>{cv::Point(70, 60)});  // one by default
}

TEST(FindPeaks, MinimumDistanceSuppressesALowerNeighbour) {
  cv::Mat q = zeros(120);
  add_blob(q, 40, 60, 0.9f, 1.0);
  add_blob(q, 55, 60, 0.6f, 1.0);  // 15 pixels away: inside a min_distance of 20
  add_blob(q, 80, 60, 0.5f, 1.0);  // 40 away
  PeakOptions all;
  all.max_peaks = 0;
  EXPECT_EQ(find_peaks(q, all), (std::vector<cv::Point>{{40, 60}, {80, 60}}));
  all.min_distance = 10;
  EXPECT_EQ(find_peaks(q, all), (std::vector<cv::Point>{{40, 60}, {55, 60}, {80, 60}}));
}

TEST(FindPeaks, PlateauGivesOnePeakAndBordersAreExcluded) {
  cv::Mat q = zeros(60);
  q.at<float>(30, 30) = q.at<float>(30, 31) = q.at<float>(31, 30) = 0.8f;
  q.at<float>(5, 50) = 1.0f;  // within min_distance (20) of the border
  PeakOptions all;
  all.max_peaks = 0;
  EXPECT_EQ(find_peaks(q, all), std::vector<cv::Point>{cv::Point(30, 30)});
  all.exclude_border = false;
  EXPECT_EQ(find_peaks(q, all), (std::vector<cv::Point>{{50, 5}, {30, 30}}));
  all.min_distance = 0;
  EXPECT_THROW(find_peaks(q, all), ValueError);
}

TEST(DetectGrasps, ReadsTheMapsAtThePeak) {
  DetectionMaps maps{zeros(80), zeros(80), zeros(80)};
  add_blob(maps.quality, 44, 33, 0.7f);
  maps.angle.setTo(0.3);
  maps.width.setTo(60);
  const std::vector<DetectedGrasp> grasps = detect_grasps(maps);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_NEAR(grasps[0].grasp.centre.x, 44, 1e-12);
  EXPECT_NEAR(grasps[0].grasp.centre.y, 33, 1e-12);
  EXPECT_NEAR(grasps[0].grasp.angle, 0.3, 1e-6);
  EXPECT_NEAR(grasps[0].grasp.opening, 60, 1e-4);
  EXPECT_NEAR(grasps[0].grasp.jaw, 30, 1e-4);
  EXPECT_NEAR(grasps[0].quality, 0.7, 1e-6);
}

TEST(DetectGrasps, UndoesARotatedZoomedResizedCrop) {
  data::CropOptions crop;
  crop.crop_size = 300;
  crop.output_size = 150;
  const data::CropTransform t({320, 240}, {640, 480}, crop, 1, 0.8);
  // A grasp at a map pixel, and the same grasp mapped back corner by corner.
  const cv::Point peak(60, 90);
  const Grasp in_maps{cv::Point2d(peak), 0.4, 40.0, 20.0};
  cv::Matx23d to_source;
  cv::invertAffineTransform(t.matrix(), to_source);
  const Grasp source = in_maps.as_rectangle().transformed(to_source).as_grasp();
  DetectionMaps maps{zeros(150), zeros(150), zeros(150)};
  maps.quality.at<float>(peak) = 1.0f;
  maps.angle.setTo(in_maps.angle);
  maps.width.setTo(in_maps.opening);
  const std::vector<DetectedGrasp> grasps = detect_grasps(maps, {}, t.matrix());
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_NEAR(grasps[0].grasp.centre.x, source.centre.x, 1e-9);
  EXPECT_NEAR(grasps[0].grasp.centre.y, source.centre.y, 1e-9);
  EXPECT_NEAR(angle_gap(grasps[0].grasp.angle, source.angle), 0.0, 1e-6);
  EXPECT_NEAR(grasps[0].grasp.opening, source.opening, 1e-4);
  EXPECT_NEAR(source.opening, 40.0 / t.length_scale(), 1e-9);
  EXPECT_NEAR(grasps[0].grasp.jaw, source.opening / 2, 1e-4);
}

}  // namespace vqgrasp::grasp
