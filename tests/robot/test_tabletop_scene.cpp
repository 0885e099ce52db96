// The simulated tabletop: deterministic, the depth image is the camera's distance to the boxes
// and the table, the true grasps project where the image shows them, and the ground-truth
// detection finds them back through GraspDetector's post-processing.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/robot/ground_truth_detection.hpp"
#include "vqgrasp/robot/tabletop_scene.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::robot {
namespace {
namespace kin = kinematics;

const kin::CameraModel& camera() {
  static const kin::CameraModel c = kin::load_camera(kin::default_camera_file());
  return c;
}

Eigen::Vector3d in_camera(const TabletopOptions& o, const Eigen::Vector3d& base) {
  return o.rig.camera_rotation.transpose() * (base - o.rig.camera_position);
}

// The median of the valid depth pixels in the 5 x 5 square about p.
double depth_about(const cv::Mat& depth, const cv::Point2d& p) {
  std::vector<float> v;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const float d = depth.at<float>(cvRound(p.y) + dy, cvRound(p.x) + dx);
      if (d > 0) v.push_back(d);
    }
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(TabletopScene, IsDeterministicAndVaries) {
  const TabletopOptions o;
  const TabletopScene a = render_tabletop_scene(camera(), o, 1, 4);
  const TabletopScene b = render_tabletop_scene(camera(), o, 1, 4);
  const TabletopScene c = render_tabletop_scene(camera(), o, 1, 5);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_L1), 0.0);
  EXPECT_EQ(a.image.size(), cv::Size(camera().width, camera().height));
  EXPECT_EQ(a.image.type(), CV_8UC3);
  EXPECT_EQ(a.depth.type(), CV_32FC1);
}

TEST(TabletopScene, DepthAndGraspsAgreeWithTheCamera) {
  const TabletopOptions o;
  int objects = 0;
  for (int index = 0; index < 6; ++index) {
    const TabletopScene s = render_tabletop_scene(camera(), o, 2, index);
    ASSERT_EQ(s.objects.size(), s.grasps.size());
    ASSERT_GE(static_cast<int>(s.objects.size()), o.min_objects);
    ASSERT_LE(static_cast<int>(s.objects.size()), o.max_objects);
    objects += static_cast<int>(s.objects.size());
    EXPECT_EQ(s.table_z, o.rig.table_z);
    for (std::size_t i = 0; i < s.grasps.size(); ++i) {
      const TabletopObject& box = s.objects[i];
      const TrueGrasp& g = s.grasps[i];
      EXPECT_NEAR(g.pose.position.z(), o.rig.table_z + box.height_m, 1e-12);
      EXPECT_NEAR(g.opening_m, box.width_m + o.grasp_margin_m, 1e-12);
      EXPECT_LE(box.width_m, 0.7 * box.length_m + 1e-12);
      // The grasp closes across the box: its x axis is perpendicular to the length axis.
      EXPECT_NEAR(
          g.pose.rotation.col(0).dot(Eigen::Vector3d(std::cos(box.yaw), std::sin(box.yaw), 0)), 0.0,
          1e-9);
      // The rectangle's centre is the top centre's pixel, and the depth there is its distance.
      const Eigen::Vector3d top = in_camera(o, g.pose.position);
      const Eigen::Vector2d pixel = kin::camera_to_pixel(camera(), top);
      const cv::Point2d centre = g.rectangle.centre();
      EXPECT_NEAR(centre.x, pixel.x(), 1e-9);
      EXPECT_NEAR(centre.y, pixel.y(), 1e-9);
      EXPECT_NEAR(depth_about(s.depth, centre), top.z(), 0.003);
      // Its opening in pixels is the opening in metres at that depth (a near top-down view).
      EXPECT_NEAR(g.rectangle.opening(), g.opening_m * camera().fx / top.z(),
                  0.06 * g.rectangle.opening());
      for (const cv::Point2d& p : g.rectangle.corners()) {
        EXPECT_LE(std::abs(p.x - 319.5), 150 - o.border_px);
        EXPECT_LE(std::abs(p.y - 239.5), 150 - o.border_px);
      }
    }
    // A corner of the image sees the table.
    const Eigen::Vector3d ray = kin::pixel_to_camera(camera(), 5, 5, 1.0);
    const Eigen::Vector3d direction = o.rig.camera_rotation * ray;
    const double table = (o.rig.table_z - o.rig.camera_position.z()) / direction.z();
    EXPECT_NEAR(depth_about(s.depth, {5, 5}), table, 0.003);
  }
  EXPECT_GT(objects, 6);  // some scenes hold more than one box
}

TEST(TabletopScene, BoxesStandOutOfTheTable) {
  const TabletopScene s = render_tabletop_scene(camera(), {}, 7, 0);
  const cv::Point2d centre = s.grasps[0].rectangle.centre();
  const cv::Vec3b on_box = s.image.at<cv::Vec3b>(cvRound(centre.y), cvRound(centre.x));
  const cv::Vec3b on_table = s.image.at<cv::Vec3b>(5, 5);
  EXPECT_GT(cv::norm(cv::Vec3d(on_box) - cv::Vec3d(on_table)), 30.0);
  // Some depth pixels are holes, as in a real depth camera.
  const double holes = 1.0 - cv::countNonZero(s.depth) / static_cast<double>(s.depth.total());
  EXPECT_NEAR(holes, TabletopOptions().depth_dropout, 0.005);
}

TEST(TabletopScene, RejectsOptionsThatDoNotFit) {
  TabletopOptions o;
  o.window_px = 500;
  EXPECT_THROW(render_tabletop_scene(camera(), o, 1, 0), ValueError);
  o = {};
  o.min_objects = 0;
  EXPECT_THROW(render_tabletop_scene(camera(), o, 1, 0), ValueError);
  o = {};
  o.rig.x_min = o.rig.x_max = 2.5;  // far outside the camera's view
  EXPECT_THROW(render_tabletop_scene(camera(), o, 1, 0), ValueError);
}

TEST(GroundTruthDetection, FindsTheTrueGraspsBack) {
  const TabletopScene s = render_tabletop_scene(camera(), {}, 2, 1);
  const detect::Detection d = ground_truth_detection(true_rectangles(s), s.image.size());
  ASSERT_FALSE(d.grasps.empty());
  EXPECT_EQ(d.maps.quality.size(), cv::Size(300, 300));
  const grasp::Grasp& found = d.grasps[0].grasp;
  EXPECT_NEAR(d.grasps[0].quality, 1.0, 0.05);
  // It is one of the true grasps, to a few pixels (the peak wanders over the flat top of the
  // blurred middle third: ties in Q are resolved in row-major order) and a degree.
  std::size_t nearest = 0;
  for (std::size_t i = 1; i < s.grasps.size(); ++i)
    if (cv::norm(s.grasps[i].rectangle.centre() - found.centre) <
        cv::norm(s.grasps[nearest].rectangle.centre() - found.centre))
      nearest = i;
  const grasp::Grasp truth = s.grasps[nearest].rectangle.as_grasp();
  EXPECT_LT(cv::norm(truth.centre - found.centre), 4.0);
  EXPECT_LT(std::abs(grasp::fold_angle(truth.angle - found.angle)), deg_to_rad(1.0));
  EXPECT_NEAR(found.opening, truth.opening, 2.0);
}

}  // namespace
}  // namespace vqgrasp::robot
