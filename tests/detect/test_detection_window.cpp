// detect_in_window: each DetectionWindow runs the GraspDetector call it names (the image centre,
// a region of interest, a centre point), so predict_grasp and plan_grasp, which both go through
// it, detect the same grasps; asking for two windows at once is refused.
#include <gtest/gtest.h>

#include <filesystem>

#include "vqgrasp/data/synthetic_scene.hpp"
#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {
namespace {

const std::filesystem::path kCheckpoint =
    std::filesystem::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";

void expect_same(const Detection& a, const Detection& b) {
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].grasp.centre, b.grasps[i].grasp.centre);
    EXPECT_EQ(a.grasps[i].grasp.angle, b.grasps[i].grasp.angle);
    EXPECT_EQ(a.grasps[i].quality, b.grasps[i].quality);
  }
  EXPECT_EQ(cv::norm(a.maps.quality, b.maps.quality, cv::NORM_INF), 0.0);
}

TEST(DetectionWindow, RunsTheDetectorCallItNames) {
  DetectorOptions options;
  options.peaks.max_peaks = 3;
  options.peaks.threshold = 0.0;
  const GraspDetector detector(kCheckpoint, options);
  const cv::Mat image = data::render_synthetic_scene(1, 0).image;
  const Detection centred = detect_in_window(detector, image, {});
  ASSERT_FALSE(centred.grasps.empty());
  expect_same(centred, detector.detect(image));

  DetectionWindow at;
  at.centre = cv::Point2d(250, 200);
  const Detection moved = detect_in_window(detector, image, {}, at);
  expect_same(moved, detector.detect_at(image, {}, *at.centre));
  EXPECT_NE(cv::norm(moved.maps.quality, centred.maps.quality, cv::NORM_INF), 0.0);

  DetectionWindow roi;
  roi.roi = cv::Rect2d(300, 150, 200, 160);
  expect_same(detect_in_window(detector, image, {}, roi), detector.detect(image, {}, *roi.roi));

  DetectionWindow both = roi;
  both.centre = at.centre;
  EXPECT_THROW(detect_in_window(detector, image, {}, both), ValueError);
}

}  // namespace
}  // namespace vqgrasp::detect
