// The ROS 1 grasp node: colour (and depth) frames in, time-synchronised; GraspDetector and
// robot::plan_grasp on each; the best grasp's pose in the robot's base frame (through the
// calibrated mapping, or the camera's tf2 transform), the rectangles as markers, an overlay image
// and a status line out; a service that returns (and publishes) the Baxter joint trajectory of
// the latest frame's grasp. It runs on live topics or, offline, on every frame of a rosbag.
// A frame that cannot be used (encoding, size, no camera_info, no transform) is logged with its
// reason, counted and skipped; the node goes on.
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <optional>
#include <string>

#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/robot/plan_grasp.hpp"
#include "vqgrasp_ros/PlanGrasp.h"

namespace vqgrasp::rosnode {

/// The node's private parameters (docs/ros.md has the table).
struct NodeSettings {
  std::string checkpoint;     ///< ~checkpoint (required): a vqgrasp checkpoint
  std::string mapping;        ///< ~mapping: mapping YAML of calibrate_mapping (unless ~use_tf)
  bool use_tf = false;        ///< ~use_tf: base <- camera from tf2 instead of ~mapping
  std::string base_frame;     ///< ~base_frame: "base"
  double tf_timeout_s = 0.2;  ///< ~tf_timeout
  std::string camera;         ///< ~camera: camera YAML; empty: the camera_info topic's
  std::string arm = "left";   ///< ~arm: left or right
  bool use_depth = true;      ///< ~use_depth: subscribe to depth (the grasp's depth, depth models)
  bool exact_sync = false;    ///< ~exact_sync: colour and depth with equal stamps only
  double sync_slop_s = 0.05;  ///< ~sync_slop: approximate synchronisation's largest gap
  int queue_size = 5;         ///< ~queue_size
  int max_grasps = 5;         ///< ~max_grasps: rectangles shown as markers
  robot::GraspPlanOptions plan;  ///< ~min_quality, ~table_distance, ~object_height, ~table_z,
                                 ///< ~safe_height, ~depth_fraction, ~rate, ~frame
  std::string bag;               ///< ~bag: run on this bag's frames, then exit
  std::string bag_out;           ///< ~bag_out: with ~bag, write the poses and plans here
};

/// Reads the parameters; ValueError naming the one at fault.
NodeSettings read_settings(const ros::NodeHandle& private_node);

class GraspNode {
 public:
  /// Loads the checkpoint, camera and mapping files (FileError or ValueError naming them),
  /// advertises ~grasp_pose, ~grasps, ~overlay, ~status, ~trajectory and ~plan_grasp, and (unless
  /// settings.bag is set) subscribes to image, depth and camera_info.
  GraspNode(ros::NodeHandle node, ros::NodeHandle private_node, NodeSettings settings);

  /// Feeds every image, depth, camera_info and tf message of settings.bag through the same
  /// synchronisation as live topics, in the bag's order. FileError naming the bag.
  void play_bag();

  struct Counts {
    int frames = 0;   ///< frames processed
    int planned = 0;  ///< of them, planned
    int refused = 0;  ///< not usable (logged with the reason)
  };
  const Counts& counts() const { return counts_; }

 private:
  using Image = sensor_msgs::Image;
  using ApproximatePolicy = message_filters::sync_policies::ApproximateTime<Image, Image>;
  using ExactPolicy = message_filters::sync_policies::ExactTime<Image, Image>;
  using ApproximateSync = message_filters::Synchronizer<ApproximatePolicy>;
  using ExactSync = message_filters::Synchronizer<ExactPolicy>;
  template <class M>
  class Source;  // message_filters input fed by hand (from a bag)

  void connect(message_filters::SimpleFilter<Image>& colour,
               message_filters::SimpleFilter<Image>& depth);
  void on_frame(const sensor_msgs::ImageConstPtr& colour, const sensor_msgs::ImageConstPtr& depth);
  void on_colour(const sensor_msgs::ImageConstPtr& colour) { on_frame(colour, nullptr); }
  void process(const sensor_msgs::Image& colour, const sensor_msgs::Image* depth);
  void on_camera_info(const sensor_msgs::CameraInfoConstPtr& info) { camera_info_ = info; }
  bool on_plan(vqgrasp_ros::PlanGrasp::Request& request,
               vqgrasp_ros::PlanGrasp::Response& response);
  /// base <- camera at the frame's stamp from tf2, as the rigid mapping it amounts to.
  kinematics::GraspMapping mapping_from_tf(const std_msgs::Header& camera) const;
  void publish_status(const ros::Time& stamp, const std::string& status);

  ros::NodeHandle node_, private_;
  NodeSettings settings_;
  detect::GraspDetector detector_;
  robot::RobotSetup setup_;
  bool camera_from_file_ = false;
  std::string image_topic_, depth_topic_, info_topic_;
  ros::Publisher pose_pub_, markers_pub_, overlay_pub_, status_pub_, trajectory_pub_;
  ros::ServiceServer plan_service_;
  ros::Subscriber info_sub_, colour_only_sub_;
  std::unique_ptr<message_filters::Subscriber<Image>> colour_sub_, depth_sub_;
  std::unique_ptr<ApproximateSync> approximate_;
  std::unique_ptr<ExactSync> exact_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  sensor_msgs::CameraInfoConstPtr camera_info_;
  /// The latest frame's plan, for ~plan_grasp.
  std::optional<robot::GraspPlanResult> latest_;
  std_msgs::Header latest_header_;
  rosbag::Bag bag_out_;
  Counts counts_;
};

}  // namespace vqgrasp::rosnode
