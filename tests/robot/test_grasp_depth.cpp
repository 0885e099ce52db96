// Depth readings of a grasp: the median over its middle third skips holes, the table is read
// under the jaws (the deeper jaw when one sees the object's side), and nothing valid is nullopt.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/robot/grasp_depth.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::robot {
namespace {

// A table at 0.80 m with a box top at 0.70 m over x in [280, 360), y in [200, 280).
cv::Mat box_depth() {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.80));
  depth(cv::Rect(280, 200, 80, 80)).setTo(0.70);
  return depth;
}

// Across the box along x: opening 120 px (the jaws 20 px beyond each side), jaw 30 px.
const grasp::Grasp kAcross{{319.5, 239.5}, 0.0, 120.0, 30.0};

TEST(GraspDepth, CentreIsTheMedianOverTheMiddleThird) {
  const cv::Mat depth = box_depth();
  const std::optional<DepthReading> centre = centre_depth(depth, kAcross);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->depth_m, 0.70, 1e-6);
  // The middle third is 40 x 30 pixels.
  EXPECT_NEAR(centre->pixels, 40 * 30, 40 + 30);
  // Holes (0 and NaN) are skipped: half of the region missing leaves the same median.
  cv::Mat holes = depth.clone();
  holes(cv::Rect(300, 225, 20, 30)).setTo(0.0);
  holes(cv::Rect(320, 225, 5, 30)).setTo(std::nan(""));
  const std::optional<DepthReading> skipped = centre_depth(holes, kAcross);
  ASSERT_TRUE(skipped);
  EXPECT_NEAR(skipped->depth_m, 0.70, 1e-6);
  EXPECT_LT(skipped->pixels, centre->pixels - 20 * 25);
  holes(cv::Rect(250, 200, 140, 80)).setTo(0.0);
  EXPECT_FALSE(centre_depth(holes, kAcross));
}

TEST(GraspDepth, EvenCountsTakeTheMeanOfTheTwoMiddleValues) {
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(0.0));
  depth.at<float>(5, 3) = 1.0f;
  depth.at<float>(5, 4) = 2.0f;
  depth.at<float>(5, 5) = 4.0f;
  depth.at<float>(5, 6) = 3.0f;
  const grasp::GraspRectangle row(
      {cv::Point2d(2.6, 4.6), cv::Point2d(6.4, 4.6), cv::Point2d(6.4, 5.4), cv::Point2d(2.6, 5.4)});
  const std::optional<DepthReading> r = median_depth(depth, row);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->pixels, 4);
  EXPECT_NEAR(r->depth_m, 2.5, 1e-12);
}

TEST(GraspDepth, TheTableIsReadUnderTheJaws) {
  cv::Mat depth = box_depth();
  std::optional<DepthReading> table = jaw_depth(depth, kAcross);
  ASSERT_TRUE(table);
  EXPECT_NEAR(table->depth_m, 0.80, 1e-6);
  // One jaw on the object's side wall (0.75 m): the other, deeper one still sees the table.
  depth(cv::Rect(250, 200, 30, 80)).setTo(0.75);
  table = jaw_depth(depth, kAcross);
  ASSERT_TRUE(table);
  EXPECT_NEAR(table->depth_m, 0.80, 1e-6);
  // Turned a quarter and narrower than the box: both jaws land on its top.
  const grasp::Grasp along{kAcross.centre, 1.5707963, 60.0, 30.0};
  table = jaw_depth(depth, along);
  ASSERT_TRUE(table);
  EXPECT_NEAR(table->depth_m, 0.70, 1e-6);
  depth.setTo(0.0);
  EXPECT_FALSE(jaw_depth(depth, kAcross));
}

TEST(GraspDepth, RejectsOtherImageTypes) {
  const cv::Mat wrong(480, 640, CV_64FC1, cv::Scalar(0.8));
  EXPECT_THROW(centre_depth(wrong, kAcross), ValueError);
  EXPECT_THROW(jaw_depth(cv::Mat(), kAcross), ValueError);
}

}  // namespace
}  // namespace vqgrasp::robot
