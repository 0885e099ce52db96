// Between ROS 1 messages and vqgrasp's types: camera frames in (colour and depth images, the
// camera's intrinsics), with every way a message can be unusable named; grasp poses, Baxter joint
// trajectories and grasp rectangles as markers out. Units as ROS's: metres, radians, x y z w.
#pragma once

#include <geometry_msgs/Pose.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/grasp/detect.hpp"
#include "vqgrasp/kinematics/baxter_model.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/pose.hpp"
#include "vqgrasp/kinematics/trajectory.hpp"

namespace vqgrasp::rosnode {

/// A colour image (rgb8, bgr8, rgba8, bgra8 or mono8) as CV_8UC3 BGR. ValueError naming `topic`
/// for an empty image, data shorter than step x height, or another encoding.
cv::Mat colour_image(const sensor_msgs::Image& image, const std::string& topic);

/// A depth image as CV_32FC1 metres: 32FC1 (metres) or 16UC1 (millimetres, as RealSense and
/// Kinect drivers publish; 0 stays a hole). ValueError naming `topic` as colour_image does.
cv::Mat depth_image(const sensor_msgs::Image& image, const std::string& topic);

/// The pinhole camera of a CameraInfo: K's fx, fy, cx, cy, D for the plumb_bob or
/// rational_polynomial model (or none), the image size. ValueError naming `topic` for a zero
/// size or focal length, or another distortion model.
kinematics::CameraModel camera_model(const sensor_msgs::CameraInfo& info, const std::string& topic);

/// The CameraInfo of a camera model (plumb_bob with its distortion, K, R = I, P = [K | 0]).
sensor_msgs::CameraInfo camera_info_message(const kinematics::CameraModel& camera,
                                            const std_msgs::Header& header);

/// A CV_8UC3 BGR image as a bgr8 message, a CV_32FC1 one as 32FC1, a CV_16UC1 one as 16UC1.
sensor_msgs::Image image_message(const cv::Mat& image, const std_msgs::Header& header);

geometry_msgs::Pose pose_message(const kinematics::Pose& pose);
kinematics::Pose pose_of(const geometry_msgs::Pose& pose);

/// The plan's waypoints as a trajectory of the arm's joints, time_from_start its time stamps;
/// the header is left for the caller.
trajectory_msgs::JointTrajectory trajectory_message(const kinematics::ArmModel& arm,
                                                    const kinematics::GraspPlan& plan);

/// Each grasp's rectangle (best first) as a closed line strip in the base frame: its corners
/// back-projected at `depth_m` and mapped like the grasp centre, the best one red, the rest green.
/// The first marker deletes the previous frame's.
visualization_msgs::MarkerArray grasp_markers(const std::vector<grasp::DetectedGrasp>& grasps,
                                              const kinematics::CameraModel& camera,
                                              const kinematics::GraspMapping& mapping,
                                              double depth_m, const std_msgs::Header& header);

}  // namespace vqgrasp::rosnode
