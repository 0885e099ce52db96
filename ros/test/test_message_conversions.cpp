// The node's message conversions, without a ROS master: colour images in every accepted encoding
// (with padded rows and the other byte order), depth in metres and millimetres, each unusable
// message refused naming its topic, camera_info both ways against the shipped camera, poses,
// Baxter trajectories and the grasp markers' geometry.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vqgrasp/kinematics/grasp_target.hpp"
#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/rosnode/message_conversions.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::rosnode {
namespace {

// An image message of `rows` x `cols` whose rows are `pad` bytes longer than their pixels.
sensor_msgs::Image message(const cv::Mat& m, const std::string& encoding, std::uint32_t pad = 0) {
  sensor_msgs::Image image;
  image.width = static_cast<std::uint32_t>(m.cols);
  image.height = static_cast<std::uint32_t>(m.rows);
  image.encoding = encoding;
  image.step = static_cast<std::uint32_t>(m.cols * m.elemSize()) + pad;
  image.data.assign(static_cast<std::size_t>(image.step) * image.height, 0xAB);
  for (int r = 0; r < m.rows; ++r)
    std::copy(m.ptr(r), m.ptr(r) + m.cols * m.elemSize(), image.data.begin() + r * image.step);
  return image;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ValueError& e) {
    return e.what();
  }
  return "no error";
}

double max_difference(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() ? cv::norm(a, b, cv::NORM_INF) : 1e9;
}

}  // namespace

TEST(MessageConversions, ColourImagesInEveryEncoding) {
  cv::Mat bgr(3, 5, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::Mat rgb, bgra, rgba, grey, grey_bgr;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(grey, grey_bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(max_difference(colour_image(message(bgr, "bgr8"), "/c"), bgr), 0);
  EXPECT_EQ(max_difference(colour_image(message(bgr, "bgr8", 7), "/c"), bgr), 0);  // padded rows
  EXPECT_EQ(max_difference(colour_image(message(rgb, "rgb8"), "/c"), bgr), 0);
  EXPECT_EQ(max_difference(colour_image(message(bgra, "bgra8"), "/c"), bgr), 0);
  EXPECT_EQ(max_difference(colour_image(message(rgba, "rgba8", 4), "/c"), bgr), 0);
  EXPECT_EQ(max_difference(colour_image(message(grey, "mono8"), "/c"), grey_bgr), 0);
}

TEST(MessageConversions, UnusableImagesAreRefusedNamingTheTopic) {
  const cv::Mat depth(4, 6, CV_32FC1, cv::Scalar(0.5));
  const std::string wrong = error_of([&] { colour_image(message(depth, "32FC1"), "/cam/image"); });
  EXPECT_NE(wrong.find("/cam/image: an image of encoding '32FC1'"), std::string::npos) << wrong;
  sensor_msgs::Image empty;
  empty.encoding = "bgr8";
  EXPECT_NE(
      error_of([&] { colour_image(empty, "/cam/image"); }).find("/cam/image: an empty image (0x0)"),
      std::string::npos);
  sensor_msgs::Image short_data = message(cv::Mat(4, 6, CV_8UC3, cv::Scalar::all(1)), "bgr8");
  short_data.data.resize(short_data.data.size() - 1);
  EXPECT_NE(error_of([&] { colour_image(short_data, "/cam/image"); }).find("71 bytes of data"),
            std::string::npos);
  sensor_msgs::Image narrow_step = message(cv::Mat(4, 6, CV_8UC3, cv::Scalar::all(1)), "bgr8");
  narrow_step.step = 17;  // shorter than a row of 18 bytes
  EXPECT_NE(error_of([&] { colour_image(narrow_step, "/cam/image"); }), "no error");
  const std::string colour_as_depth = error_of([&] {
    depth_image(message(cv::Mat(2, 2, CV_8UC3, cv::Scalar::all(3)), "bgr8"), "/cam/depth");
  });
  EXPECT_NE(colour_as_depth.find("/cam/depth: an image of encoding 'bgr8'; expected 32FC1"),
            std::string::npos)
      << colour_as_depth;
}

TEST(MessageConversions, DepthInMetresOrMillimetresEitherByteOrder) {
  const cv::Mat metres = (cv::Mat_<float>(2, 3) << 0.5f, 0.0f, 1.25f, 0.75f, 2.0f, 0.001f);
  EXPECT_EQ(max_difference(depth_image(message(metres, "32FC1", 4), "/d"), metres), 0);
  const cv::Mat mm = (cv::Mat_<std::uint16_t>(2, 3) << 500, 0, 1250, 750, 2000, 1);
  EXPECT_LT(max_difference(depth_image(message(mm, "16UC1"), "/d"), metres), 1e-7);
  // The same millimetres written big-endian.
  sensor_msgs::Image big = message(mm, "16UC1");
  big.is_bigendian = true;
  for (std::size_t i = 0; i + 1 < big.data.size(); i += 2) std::swap(big.data[i], big.data[i + 1]);
  EXPECT_LT(max_difference(depth_image(big, "/d"), metres), 1e-7);
}

TEST(MessageConversions, CameraInfoBothWaysWithTheShippedCamera) {
  const kinematics::CameraModel shipped =
      kinematics::load_camera(kinematics::default_camera_file());
  std_msgs::Header header;
  header.frame_id = "camera_color_optical_frame";
  const sensor_msgs::CameraInfo info = camera_info_message(shipped, header);
  EXPECT_EQ(info.header.frame_id, "camera_color_optical_frame");
  EXPECT_EQ(info.P[0], shipped.fx);
  EXPECT_EQ(info.P[6], shipped.cy);
  const kinematics::CameraModel back = camera_model(info, "/info");
  EXPECT_EQ(back.fx, shipped.fx);
  EXPECT_EQ(back.fy, shipped.fy);
  EXPECT_EQ(back.cx, shipped.cx);
  EXPECT_EQ(back.cy, shipped.cy);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.height, 480);
  // A camera's pixel back-projects to the same point through either model.
  const Eigen::Vector3d a = kinematics::pixel_to_camera(shipped, 100, 400, 0.7);
  const Eigen::Vector3d b = kinematics::pixel_to_camera(back, 100, 400, 0.7);
  EXPECT_LT((a - b).norm(), 1e-12);
  sensor_msgs::CameraInfo bad = info;
  bad.width = 0;
  EXPECT_NE(error_of([&] { camera_model(bad, "/info"); }).find("/info: camera_info of size 0x480"),
            std::string::npos);
  bad = info;
  bad.K[0] = 0;
  EXPECT_NE(error_of([&] { camera_model(bad, "/info"); }).find("are not positive"),
            std::string::npos);
  bad = info;
  bad.distortion_model = "equidistant";
  EXPECT_NE(error_of([&] { camera_model(bad, "/info"); }).find("'equidistant'"), std::string::npos);
}

TEST(MessageConversions, PosesAndBaxterTrajectories) {
  const kinematics::Pose pose =
      kinematics::make_pose({0.7, -0.2, 0.05}, kinematics::rpy_to_quaternion({kPi, 0, 0.4}));
  const geometry_msgs::Pose m = pose_message(pose);
  EXPECT_DOUBLE_EQ(m.position.y, -0.2);
  EXPECT_LT(kinematics::rotation_angle_between(pose_of(m).rotation, pose.rotation), 1e-12);
  EXPECT_NEAR(m.orientation.x * m.orientation.x + m.orientation.y * m.orientation.y +
                  m.orientation.z * m.orientation.z + m.orientation.w * m.orientation.w,
              1.0, 1e-12);
  const kinematics::ArmModel arm = kinematics::ArmModel::load(kinematics::Arm::kRight);
  kinematics::GraspPlan plan;
  for (int i = 0; i < 3; ++i) {
    kinematics::Waypoint w;
    w.time_s = 0.1 * i;
    w.joints = arm.neutral();
    w.joints[0] += 0.05 * i;
    plan.waypoints.push_back(w);
  }
  const trajectory_msgs::JointTrajectory t = trajectory_message(arm, plan);
  ASSERT_EQ(t.joint_names.size(), 7u);
  EXPECT_EQ(t.joint_names[0], "right_s0");
  EXPECT_EQ(t.joint_names[6], "right_w2");
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_DOUBLE_EQ(t.points[2].positions[0], arm.neutral()[0] + 0.1);
  EXPECT_DOUBLE_EQ(t.points[2].positions[3], arm.neutral()[3]);
  EXPECT_NEAR(t.points[2].time_from_start.toSec(), 0.2, 1e-9);
}

TEST(MessageConversions, GraspMarkersAreTheRectanglesMappedToTheBase) {
  const kinematics::CameraModel camera = kinematics::load_camera(kinematics::default_camera_file());
  kinematics::RigidMapping rigid;  // base <- camera: 0.8 m above the table, looking down
  rigid.rotation = kinematics::rpy_to_rotation({kPi, 0, 0});
  rigid.translation = {0.6, 0.1, 0.85};
  const kinematics::GraspMapping mapping = rigid;
  grasp::DetectedGrasp best, second;
  best.grasp = {{320, 240}, 0.3, 60, 20};
  second.grasp = {{200, 300}, -0.5, 40, 15};
  std_msgs::Header header;
  header.frame_id = "base";
  const visualization_msgs::MarkerArray a =
      grasp_markers({best, second}, camera, mapping, 0.8, header);
  ASSERT_EQ(a.markers.size(), 3u);
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::DELETEALL);
  const visualization_msgs::Marker& m = a.markers[1];
  EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
  EXPECT_EQ(m.header.frame_id, "base");
  EXPECT_EQ(m.color.r, 1.0f);
  EXPECT_EQ(a.markers[2].color.g, 1.0f);
  ASSERT_EQ(m.points.size(), 5u);  // closed
  EXPECT_EQ(m.points[0].x, m.points[4].x);
  const auto corners = best.grasp.as_rectangle().corners();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d expected =
        rigid.rotation * kinematics::pixel_to_camera(camera, corners[static_cast<std::size_t>(k)].x,
                                                     corners[static_cast<std::size_t>(k)].y, 0.8) +
        rigid.translation;
    const auto& p = m.points[static_cast<std::size_t>(k)];
    EXPECT_LT((Eigen::Vector3d(p.x, p.y, p.z) - expected).norm(), 1e-12) << k;
    EXPECT_NEAR(p.z, 0.05, 1e-9);  // on the plane 0.8 m below the camera
  }
  // The opening edge is the grasp's opening at that depth.
  const double opening = std::hypot(m.points[1].x - m.points[0].x, m.points[1].y - m.points[0].y);
  EXPECT_NEAR(opening, 60 * 0.8 / camera.fx, 0.002);
}

}  // namespace vqgrasp::rosnode
