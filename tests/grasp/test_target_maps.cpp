// Target maps: the middle third of each positive rectangle gets Q = 1, its angle and opening.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/grasp/target_maps.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {

TEST(TargetMaps, FillTheMiddleThirdAlongTheGraspAxis) {
  // Opening 30 along x, jaw 20: the middle third spans x 45..55 and y 30..50 (11 x 21 pixels).
  const Grasp g{{50, 40}, 0.0, 30, 20};
  const TargetMaps maps = draw_targets({g.as_rectangle()}, {100, 80});
  ASSERT_EQ(maps.quality.size(), cv::Size(100, 80));
  ASSERT_EQ(maps.quality.type(), CV_32FC1);
  EXPECT_EQ(cv::countNonZero(maps.quality), 11 * 21);
  EXPECT_EQ(maps.quality.at<float>(40, 45), 1.0f);
  EXPECT_EQ(maps.quality.at<float>(40, 44), 0.0f);
  EXPECT_EQ(maps.quality.at<float>(30, 50), 1.0f);
  EXPECT_EQ(maps.quality.at<float>(29, 50), 0.0f);
  EXPECT_FLOAT_EQ(maps.width.at<float>(40, 50), 30.0f);
  EXPECT_EQ(cv::countNonZero(maps.width), cv::countNonZero(maps.quality));
}

TEST(TargetMaps, LaterRectanglesOverwriteAndAnglesAreStored) {
  const Grasp a{{50, 40}, 0.3, 45, 20};
  const Grasp b{{52, 40}, -0.6, 60, 20};
  const TargetMaps maps = draw_targets({a.as_rectangle(), b.as_rectangle()}, {100, 80});
  EXPECT_NEAR(maps.angle.at<float>(40, 52), -0.6, 1e-6);
  EXPECT_FLOAT_EQ(maps.width.at<float>(40, 52), 60.0f);
  const TargetMaps only_a = draw_targets({a.as_rectangle()}, {100, 80});
  EXPECT_NEAR(only_a.angle.at<float>(40, 50), 0.3, 1e-6);
}

TEST(TargetMaps, NetworkTargetsEncodeAngleTwiceAndNormaliseWidth) {
  const Grasp g{{50, 40}, 0.5, 300, 20};  // wider than 150 px: clipped to 1
  const Grasp h{{10, 10}, -0.25, 75, 12};
  const NetworkMaps<cv::Mat> t =
      network_targets(draw_targets({g.as_rectangle(), h.as_rectangle()}, {100, 80}));
  EXPECT_NEAR(t.cos2.at<float>(40, 50), std::cos(1.0), 1e-6);
  EXPECT_NEAR(t.sin2.at<float>(40, 50), std::sin(1.0), 1e-6);
  EXPECT_FLOAT_EQ(t.width.at<float>(40, 50), 1.0f);
  EXPECT_FLOAT_EQ(t.width.at<float>(10, 10), 0.5f);
  EXPECT_NEAR(t.sin2.at<float>(10, 10), std::sin(-0.5), 1e-6);
  // Outside every grasp: Q = 0, angle 0, so cos 2θ = 1 as in GGCNN.
  EXPECT_EQ(t.quality.at<float>(79, 99), 0.0f);
  EXPECT_EQ(t.cos2.at<float>(79, 99), 1.0f);
  EXPECT_EQ(t.sin2.at<float>(79, 99), 0.0f);
  EXPECT_THROW(network_targets(draw_targets({}, {4, 4}), 0.0), ValueError);
}

}  // namespace vqgrasp::grasp
