// The grasp node (grasp_node.hpp): parameters, subscriptions and synchronisation, one frame's
// detection and plan, what is published, the planning service and the offline bag run.
#include "vqgrasp/rosnode/grasp_node.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>

#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/rosnode/message_conversions.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::rosnode {
namespace {

// The parameter `name` into `value` when it is set; ValueError when it has another type.
template <class T>
bool read(const ros::NodeHandle& node, const std::string& name, T& value) {
  if (!node.hasParam(name)) return false;
  if (!node.getParam(name, value))
    throw ValueError("the parameter " + node.resolveName(name) + " has the wrong type");
  return true;
}
template <class T>
void read(const ros::NodeHandle& node, const std::string& name, std::optional<T>& value) {
  T v{};
  if (read(node, name, v)) value = v;
}

detect::DetectorOptions detector_options(const NodeSettings& s) {
  detect::DetectorOptions options;
  options.peaks.max_peaks = s.max_grasps;
  return options;
}

// Whether the plan mapped a grasp worth showing: an object's grasp, planned or out of the arm's
// reach or limits (not a grasp of the bare table).
bool has_target(const robot::GraspPlanResult& r) {
  return r.grasp &&
         (r.status == robot::PlanStatus::kPlanned || r.status == robot::PlanStatus::kUnreachable ||
          r.status == robot::PlanStatus::kJointLimits);
}

ros::Time bag_time(const ros::Time& stamp) {
  return stamp < ros::TIME_MIN ? ros::TIME_MIN : stamp;
}

}  // namespace

NodeSettings read_settings(const ros::NodeHandle& p) {
  NodeSettings s;
  read(p, "checkpoint", s.checkpoint);
  if (s.checkpoint.empty())
    throw ValueError("the parameter " + p.resolveName("checkpoint") +
                     " (the vqgrasp checkpoint to run) is not set");
  read(p, "mapping", s.mapping);
  read(p, "use_tf", s.use_tf);
  if (!s.use_tf && s.mapping.empty())
    throw ValueError("neither " + p.resolveName("mapping") + " (a mapping YAML) nor " +
                     p.resolveName("use_tf") + " is set: the base frame cannot be reached");
  s.base_frame = "base";
  read(p, "base_frame", s.base_frame);
  read(p, "tf_timeout", s.tf_timeout_s);
  read(p, "camera", s.camera);
  read(p, "arm", s.arm);
  if (s.arm != "left" && s.arm != "right")
    throw ValueError("the parameter " + p.resolveName("arm") + " is '" + s.arm +
                     "'; expected left or right");
  read(p, "use_depth", s.use_depth);
  read(p, "exact_sync", s.exact_sync);
  read(p, "sync_slop", s.sync_slop_s);
  read(p, "queue_size", s.queue_size);
  read(p, "max_grasps", s.max_grasps);
  if (s.queue_size < 1 || s.max_grasps < 1 || !(s.sync_slop_s >= 0) || !(s.tf_timeout_s >= 0))
    throw ValueError(
        "~queue_size and ~max_grasps must be at least 1, ~sync_slop and ~tf_timeout "
        "not negative");
  read(p, "min_quality", s.plan.min_quality);
  read(p, "table_distance", s.plan.table_distance_m);
  read(p, "object_height", s.plan.object_height_m);
  read(p, "table_z", s.plan.trajectory.table_z);
  read(p, "safe_height", s.plan.trajectory.safe_height_m);
  read(p, "depth_fraction", s.plan.trajectory.depth_fraction);
  read(p, "rate", s.plan.trajectory.rate_hz);
  read(p, "frame", s.plan.trajectory.frame);
  if (!s.use_depth && !(s.plan.table_distance_m && s.plan.object_height_m))
    throw ValueError("without depth (" + p.resolveName("use_depth") + " false) both " +
                     p.resolveName("table_distance") + " and " + p.resolveName("object_height") +
                     " are needed");
  read(p, "bag", s.bag);
  read(p, "bag_out", s.bag_out);
  if (!s.bag_out.empty() && s.bag.empty())
    throw ValueError(p.resolveName("bag_out") + " is set without " + p.resolveName("bag"));
  return s;
}

template <class M>
class GraspNode::Source : public message_filters::SimpleFilter<M> {
 public:
  void add(const boost::shared_ptr<const M>& message) { this->signalMessage(message); }
};

GraspNode::GraspNode(ros::NodeHandle node, ros::NodeHandle private_node, NodeSettings settings)
    : node_(node),
      private_(private_node),
      settings_(std::move(settings)),
      detector_(settings_.checkpoint, detector_options(settings_)) {
  if (detector_.input() != data::InputKind::kRgb && !settings_.use_depth)
    throw ValueError(settings_.checkpoint + ": the model reads depth, and " +
                     private_.resolveName("use_depth") + " is false");
  setup_.arm = kinematics::ArmModel::load(kinematics::parse_arm(settings_.arm));
  camera_from_file_ = !settings_.camera.empty();
  if (camera_from_file_) setup_.camera = kinematics::load_camera(settings_.camera);
  if (!settings_.use_tf) setup_.mapping = kinematics::load_mapping(settings_.mapping);
  image_topic_ = node_.resolveName("image");
  depth_topic_ = node_.resolveName("depth");
  info_topic_ = node_.resolveName("camera_info");
  pose_pub_ = private_.advertise<geometry_msgs::PoseStamped>("grasp_pose", 5);
  markers_pub_ = private_.advertise<visualization_msgs::MarkerArray>("grasps", 5);
  overlay_pub_ = private_.advertise<sensor_msgs::Image>("overlay", 2);
  status_pub_ = private_.advertise<std_msgs::String>("status", 20);
  trajectory_pub_ = private_.advertise<trajectory_msgs::JointTrajectory>("trajectory", 1, true);
  plan_service_ = private_.advertiseService("plan_grasp", &GraspNode::on_plan, this);
  if (settings_.use_tf && settings_.bag.empty())
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, node_);
  if (!settings_.bag.empty()) return;
  if (!camera_from_file_)
    info_sub_ = node_.subscribe("camera_info", 1, &GraspNode::on_camera_info, this);
  if (!settings_.use_depth) {
    colour_only_sub_ = node_.subscribe("image", settings_.queue_size, &GraspNode::on_colour, this);
    return;
  }
  colour_sub_ =
      std::make_unique<message_filters::Subscriber<Image>>(node_, "image", settings_.queue_size);
  depth_sub_ =
      std::make_unique<message_filters::Subscriber<Image>>(node_, "depth", settings_.queue_size);
  connect(*colour_sub_, *depth_sub_);
}

void GraspNode::connect(message_filters::SimpleFilter<Image>& colour,
                        message_filters::SimpleFilter<Image>& depth) {
  const auto callback =
      boost::bind(&GraspNode::on_frame, this, boost::placeholders::_1, boost::placeholders::_2);
  const auto queue = static_cast<std::uint32_t>(settings_.queue_size);
  if (settings_.exact_sync) {
    exact_ = std::make_unique<ExactSync>(ExactPolicy(queue), colour, depth);
    exact_->registerCallback(callback);
  } else {
    approximate_ = std::make_unique<ApproximateSync>(ApproximatePolicy(queue), colour, depth);
    approximate_->setMaxIntervalDuration(ros::Duration(settings_.sync_slop_s));
    approximate_->registerCallback(callback);
  }
}

void GraspNode::play_bag() {
  rosbag::Bag bag;
  try {
    bag.open(settings_.bag, rosbag::bagmode::Read);
    if (!settings_.bag_out.empty()) bag_out_.open(settings_.bag_out, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw FileError(bag.isOpen() ? settings_.bag_out : settings_.bag, e.what());
  }
  Source<Image> colour, depth;
  if (settings_.use_depth) connect(colour, depth);
  int foreign = 0;  // messages on our topics of another type
  try {
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      const std::string& topic = m.getTopic();
      if (topic == image_topic_ || (topic == depth_topic_ && settings_.use_depth)) {
        const sensor_msgs::ImageConstPtr image = m.instantiate<Image>();
        if (!image)
          ++foreign;
        else if (topic == depth_topic_)
          depth.add(image);
        else if (settings_.use_depth)
          colour.add(image);
        else
          on_colour(image);
      } else if (topic == info_topic_ && !camera_from_file_) {
        const sensor_msgs::CameraInfoConstPtr info = m.instantiate<sensor_msgs::CameraInfo>();
        if (info)
          on_camera_info(info);
        else
          ++foreign;
      } else if ((topic == "/tf" || topic == "/tf_static") && settings_.use_tf) {
        if (const auto tf = m.instantiate<tf2_msgs::TFMessage>())
          for (const geometry_msgs::TransformStamped& t : tf->transforms)
            tf_buffer_.setTransform(t, "bag", topic == "/tf_static");
      }
    }
  } catch (const rosbag::BagException& e) {
    throw FileError(settings_.bag, e.what());
  }
  if (foreign)
    ROS_WARN_STREAM(settings_.bag << ": " << foreign
                                  << " messages on the node's topics were not images or "
                                     "camera_info, and were skipped");
  bag_out_.close();
  approximate_.reset();
  exact_.reset();
}

void GraspNode::on_frame(const sensor_msgs::ImageConstPtr& colour,
                         const sensor_msgs::ImageConstPtr& depth) {
  // Whatever goes wrong with one frame (an OpenCV or ROS exception too) is that frame's.
  try {
    process(*colour, depth.get());
  } catch (const std::exception& e) {
    ++counts_.refused;
    ROS_WARN_STREAM("frame at t=" << colour->header.stamp << " refused (" << counts_.refused
                                  << " so far): " << e.what());
    publish_status(colour->header.stamp, std::string("refused: ") + e.what());
  }
}

void GraspNode::process(const sensor_msgs::Image& colour, const sensor_msgs::Image* depth) {
  const cv::Mat bgr = colour_image(colour, image_topic_);
  cv::Mat depth_m;
  if (depth) {
    depth_m = depth_image(*depth, depth_topic_);
    if (depth_m.size() != bgr.size())
      throw ValueError(depth_topic_ + ": a depth image of " + std::to_string(depth_m.cols) + "x" +
                       std::to_string(depth_m.rows) + " beside a colour image of " +
                       std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " on " +
                       image_topic_);
  }
  if (!camera_from_file_) {
    if (!camera_info_)
      throw ValueError("no camera_info on " + info_topic_ + " yet (or give " +
                       private_.resolveName("camera") + " a camera file)");
    setup_.camera = camera_model(*camera_info_, info_topic_);
  }
  if (settings_.use_tf) setup_.mapping = mapping_from_tf(colour.header);
  const robot::ImagePlan p = robot::plan_grasp(setup_, detector_, bgr, depth_m, {}, settings_.plan);
  const robot::GraspPlanResult& r = p.result;
  ++counts_.frames;
  counts_.planned += r.planned();
  std_msgs::Header base = colour.header;
  base.frame_id = settings_.base_frame;
  if (has_target(r)) {
    geometry_msgs::PoseStamped pose;
    pose.header = base;
    pose.pose = pose_message(r.target.pose);
    pose_pub_.publish(pose);
    if (bag_out_.isOpen()) bag_out_.write(pose_pub_.getTopic(), bag_time(base.stamp), pose);
    markers_pub_.publish(
        grasp_markers(p.detection.grasps, setup_.camera, setup_.mapping, r.depth_m, base));
  }
  if (overlay_pub_.getNumSubscribers() > 0) {
    std::vector<grasp::GraspRectangle> rectangles;
    for (const grasp::DetectedGrasp& g : p.detection.grasps)
      rectangles.push_back(g.grasp.as_rectangle());
    overlay_pub_.publish(
        image_message(grasp::overlay_panel(bgr, {}, rectangles, p.detection.maps), colour.header));
  }
  latest_ = r;
  latest_header_ = base;
  publish_status(colour.header.stamp, std::string(robot::to_string(r.status)) +
                                          (r.reason.empty() ? "" : ": " + r.reason));
  if (bag_out_.isOpen() && r.planned()) {
    trajectory_msgs::JointTrajectory t = trajectory_message(setup_.arm, r.plan);
    t.header = base;
    bag_out_.write(trajectory_pub_.getTopic(), bag_time(base.stamp), t);
  }
}

void GraspNode::publish_status(const ros::Time& stamp, const std::string& status) {
  std_msgs::String s;
  s.data = status;
  status_pub_.publish(s);
  if (bag_out_.isOpen()) bag_out_.write(status_pub_.getTopic(), bag_time(stamp), s);
}

bool GraspNode::on_plan(vqgrasp_ros::PlanGrasp::Request&,
                        vqgrasp_ros::PlanGrasp::Response& response) {
  if (!latest_) {
    response.status = "no_frame";
    response.reason = "no frame has been processed yet";
    return true;
  }
  const robot::GraspPlanResult& r = *latest_;
  response.status = robot::to_string(r.status);
  response.reason = r.reason;
  if (has_target(r)) {
    response.grasp_pose.header = latest_header_;
    response.grasp_pose.pose = pose_message(r.target.pose);
  }
  if (!r.planned()) return true;
  response.trajectory = trajectory_message(setup_.arm, r.plan);
  response.trajectory.header = latest_header_;
  for (const kinematics::Waypoint& w : r.plan.waypoints)
    response.gripper_closed.push_back(w.gripper_closed);
  trajectory_pub_.publish(response.trajectory);
  return true;
}

kinematics::GraspMapping GraspNode::mapping_from_tf(const std_msgs::Header& camera) const {
  if (camera.frame_id.empty())
    throw ValueError(image_topic_ + ": an image without a frame_id, which " +
                     private_.resolveName("use_tf") + " needs");
  geometry_msgs::TransformStamped t;
  try {
    const double timeout = settings_.bag.empty() ? settings_.tf_timeout_s : 0.0;
    t = tf_buffer_.lookupTransform(settings_.base_frame, camera.frame_id, camera.stamp,
                                   ros::Duration(timeout));
  } catch (const tf2::TransformException& e) {
    throw ValueError("no transform " + settings_.base_frame + " <- " + camera.frame_id + ": " +
                     e.what());
  }
  const auto& q = t.transform.rotation;
  const auto& v = t.transform.translation;
  kinematics::RigidMapping m;
  m.rotation = kinematics::quaternion_to_rotation({q.x, q.y, q.z, q.w});
  m.translation = {v.x, v.y, v.z};
  // A grasp's angle turns with the camera's x axis seen in the base's xy plane (for a camera that
  // looks down, as the paper's top-down grasps assume).
  m.yaw_offset = std::atan2(m.rotation(1, 0), m.rotation(0, 0));
  return m;
}

}  // namespace vqgrasp::rosnode
