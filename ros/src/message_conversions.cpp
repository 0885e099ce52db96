// Camera messages in, poses, trajectories and markers out (message_conversions.hpp).
#include "vqgrasp/rosnode/message_conversions.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/kinematics/grasp_target.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::rosnode {
namespace {

bool host_is_big_endian() {
  const std::uint16_t one = 1;
  return *reinterpret_cast<const std::uint8_t*>(&one) == 0;
}

// The image's rows as a matrix of `type` (copied, so that the message may go), or ValueError.
cv::Mat rows_of(const sensor_msgs::Image& image, int type, const std::string& topic) {
  if (image.width == 0 || image.height == 0)
    throw ValueError(topic + ": an empty image (" + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + ")");
  const std::size_t row = image.width * CV_ELEM_SIZE(type);
  if (image.step < row || image.data.size() < static_cast<std::size_t>(image.step) * image.height)
    throw ValueError(topic + ": " + std::to_string(image.data.size()) + " bytes of data for a " +
                     std::to_string(image.width) + "x" + std::to_string(image.height) + " " +
                     image.encoding + " image with rows of " + std::to_string(image.step) +
                     " bytes");
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), type,
                     const_cast<std::uint8_t*>(image.data.data()), image.step);
  cv::Mat out = view.clone();
  if (CV_ELEM_SIZE1(type) > 1 && static_cast<bool>(image.is_bigendian) != host_is_big_endian()) {
    const std::size_t size = CV_ELEM_SIZE1(type);
    for (int r = 0; r < out.rows; ++r)
      for (std::uint8_t* p = out.ptr(r); p < out.ptr(r) + row; p += size) std::reverse(p, p + size);
  }
  return out;
}

[[noreturn]] void wrong_encoding(const sensor_msgs::Image& image, const std::string& topic,
                                 const std::string& expected) {
  throw ValueError(topic + ": an image of encoding '" + image.encoding + "'; expected " + expected);
}

}  // namespace

cv::Mat colour_image(const sensor_msgs::Image& image, const std::string& topic) {
  const std::string& e = image.encoding;
  cv::Mat bgr;
  if (e == "bgr8") return rows_of(image, CV_8UC3, topic);
  if (e == "rgb8")
    cv::cvtColor(rows_of(image, CV_8UC3, topic), bgr, cv::COLOR_RGB2BGR);
  else if (e == "bgra8")
    cv::cvtColor(rows_of(image, CV_8UC4, topic), bgr, cv::COLOR_BGRA2BGR);
  else if (e == "rgba8")
    cv::cvtColor(rows_of(image, CV_8UC4, topic), bgr, cv::COLOR_RGBA2BGR);
  else if (e == "mono8")
    cv::cvtColor(rows_of(image, CV_8UC1, topic), bgr, cv::COLOR_GRAY2BGR);
  else
    wrong_encoding(image, topic, "rgb8, bgr8, rgba8, bgra8 or mono8 for a colour image");
  return bgr;
}

cv::Mat depth_image(const sensor_msgs::Image& image, const std::string& topic) {
  if (image.encoding == "32FC1") return rows_of(image, CV_32FC1, topic);
  if (image.encoding != "16UC1" && image.encoding != "mono16")
    wrong_encoding(image, topic, "32FC1 (metres) or 16UC1 (millimetres) for a depth image");
  cv::Mat metres;
  rows_of(image, CV_16UC1, topic).convertTo(metres, CV_32FC1, 1e-3);
  return metres;
}

kinematics::CameraModel camera_model(const sensor_msgs::CameraInfo& info,
                                     const std::string& topic) {
  kinematics::CameraModel camera;
  camera.fx = info.K[0];
  camera.fy = info.K[4];
  camera.cx = info.K[2];
  camera.cy = info.K[5];
  camera.width = static_cast<int>(info.width);
  camera.height = static_cast<int>(info.height);
  if (camera.width <= 0 || camera.height <= 0)
    throw ValueError(topic + ": camera_info of size " + std::to_string(info.width) + "x" +
                     std::to_string(info.height));
  if (!(camera.fx > 0) || !(camera.fy > 0))
    throw ValueError(topic + ": camera_info whose focal lengths (K[0] " +
                     std::to_string(info.K[0]) + ", K[4] " + std::to_string(info.K[4]) +
                     ") are not positive");
  const std::string& model = info.distortion_model;
  if (model != "plumb_bob" && model != "rational_polynomial" && !(model.empty() && info.D.empty()))
    throw ValueError(topic + ": camera_info with the distortion model '" + model +
                     "'; expected plumb_bob or rational_polynomial");
  camera.distortion.assign(info.D.begin(), info.D.end());
  if (std::all_of(info.D.begin(), info.D.end(), [](double d) { return d == 0.0; }))
    camera.distortion.clear();
  return camera;
}

sensor_msgs::CameraInfo camera_info_message(const kinematics::CameraModel& camera,
                                            const std_msgs::Header& header) {
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = static_cast<std::uint32_t>(camera.width);
  info.height = static_cast<std::uint32_t>(camera.height);
  info.distortion_model = "plumb_bob";
  info.D = camera.distortion;
  info.D.resize(std::max<std::size_t>(info.D.size(), 5), 0.0);
  if (info.D.size() > 5) info.distortion_model = "rational_polynomial";
  info.K = {camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {camera.fx, 0, camera.cx, 0, 0, camera.fy, camera.cy, 0, 0, 0, 1, 0};
  return info;
}

sensor_msgs::Image image_message(const cv::Mat& image, const std_msgs::Header& header) {
  if (image.type() != CV_8UC3 && image.type() != CV_32FC1 && image.type() != CV_16UC1)
    throw ValueError("image_message: an image that is not CV_8UC3, CV_32FC1 or CV_16UC1");
  sensor_msgs::Image m;
  m.header = header;
  m.height = static_cast<std::uint32_t>(image.rows);
  m.width = static_cast<std::uint32_t>(image.cols);
  m.encoding = image.type() == CV_8UC3 ? "bgr8" : image.type() == CV_32FC1 ? "32FC1" : "16UC1";
  m.is_bigendian = host_is_big_endian();
  m.step = static_cast<std::uint32_t>(image.cols * image.elemSize());
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int r = 0; r < image.rows; ++r)
    std::copy(image.ptr(r), image.ptr(r) + m.step,
              m.data.begin() + static_cast<std::ptrdiff_t>(r) * m.step);
  return m;
}

geometry_msgs::Pose pose_message(const kinematics::Pose& pose) {
  geometry_msgs::Pose m;
  m.position.x = pose.position.x();
  m.position.y = pose.position.y();
  m.position.z = pose.position.z();
  const kinematics::Quaternion q = pose.quaternion();
  m.orientation.x = q.x;
  m.orientation.y = q.y;
  m.orientation.z = q.z;
  m.orientation.w = q.w;
  return m;
}

kinematics::Pose pose_of(const geometry_msgs::Pose& pose) {
  const auto& q = pose.orientation;
  return kinematics::make_pose({pose.position.x, pose.position.y, pose.position.z},
                               {q.x, q.y, q.z, q.w});
}

trajectory_msgs::JointTrajectory trajectory_message(const kinematics::ArmModel& arm,
                                                    const kinematics::GraspPlan& plan) {
  trajectory_msgs::JointTrajectory t;
  t.joint_names = arm.joint_names();
  for (const kinematics::Waypoint& w : plan.waypoints) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions.assign(w.joints.data(), w.joints.data() + w.joints.size());
    p.time_from_start = ros::Duration(w.time_s);
    t.points.push_back(std::move(p));
  }
  return t;
}

visualization_msgs::MarkerArray grasp_markers(const std::vector<grasp::DetectedGrasp>& grasps,
                                              const kinematics::CameraModel& camera,
                                              const kinematics::GraspMapping& mapping,
                                              double depth_m, const std_msgs::Header& header) {
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const grasp::Grasp& g = grasps[i].grasp;
    visualization_msgs::Marker m;
    m.header = header;
    m.ns = "grasps";
    m.id = static_cast<int>(i);
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = 0.003;
    m.color.a = 1.0f;
    (i == 0 ? m.color.r : m.color.g) = 1.0f;
    const auto corners = g.as_rectangle().corners();
    for (int k = 0; k <= 4; ++k) {
      const cv::Point2d& c = corners[static_cast<std::size_t>(k % 4)];
      const kinematics::RobotGrasp at =
          kinematics::robot_grasp(camera, mapping, {c.x, c.y, g.angle, 0.0, depth_m});
      geometry_msgs::Point p;
      p.x = at.pose.position.x();
      p.y = at.pose.position.y();
      p.z = at.pose.position.z();
      m.points.push_back(p);
    }
    markers.markers.push_back(std::move(m));
  }
  return markers;
}

}  // namespace vqgrasp::rosnode
