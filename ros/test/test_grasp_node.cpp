// The grasp node as a process against a real roscore (started by the test on a free port): on
// live topics its pose and plan are plan_grasp's for the same real Cornell frame, camera and
// mapping (calibrate_mapping's synthetic rig, its camera raised to Cornell's height), the
// trajectory has Baxter's joint names, stays within the joint limits and above the table; bad
// messages (a colour image of a depth encoding, an empty image, depth of another size, no
// camera_info yet) are logged with their reason, publish no pose and never stop it; it runs on the
// shipped bag of real frames; with ~use_tf the camera's transform replaces the mapping; settings it
// cannot use stop it at once with one line naming them.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "detect/tool_runner.hpp"
#include "robot/rig_mapping.hpp"
#include "ros_session.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/rosnode/message_conversions.hpp"
#include "vqgrasp/support/units.hpp"
#include "vqgrasp_ros/PlanGrasp.h"

namespace vqgrasp::rosnode {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::Inbox;
using testing::Process;
using testing::wait_until;
using vqgrasp::testing::cornell_dir;
using vqgrasp::testing::quoted;
using vqgrasp::testing::run_tool;

const fs::path kCheckpoint = fs::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";
const fs::path kBag = fs::path(VQG_ROS_FIXTURE_DIR) / "cornell_frames.bag";

// One roscore per test process (ctest runs each test in its own).
class RosMaster : public ::testing::Environment {
 public:
  void SetUp() override {
    session_ = std::make_unique<testing::RosSession>(
        vqgrasp::testing::process_scratch_folder() / "ros_home", "grasp_node_test");
  }
  void TearDown() override { session_.reset(); }

 private:
  std::unique_ptr<testing::RosSession> session_;
};
[[maybe_unused]] const auto* const kMaster = ::testing::AddGlobalTestEnvironment(new RosMaster);

class GraspNodeTest : public vqgrasp::testing::CornellToolTest {
 protected:
  void SetUp() override {
    CornellToolTest::SetUp();
    if (IsSkipped()) return;
    ASSERT_TRUE(vqgrasp::testing::fit_synthetic_rig_mapping(dir_, mapping()));
    // The synthetic rig's camera is 0.8 m above the table; Cornell's camera saw it from about
    // 1.2 m, so the rig's camera is raised by 0.4 m to put the objects where Baxter reaches.
    auto rigid = std::get<kinematics::RigidMapping>(kinematics::load_mapping(mapping().string()));
    rigid.translation.z() += 0.4;
    kinematics::save_mapping(rigid, mapping().string());
    camera_ = kinematics::load_camera(kinematics::default_camera_file());
  }
  fs::path mapping() const { return dir_ / "rigid.yaml"; }

  // grasp_node named `name`, on /<name>_in/{image,depth,camera_info}, with `more` parameters.
  std::unique_ptr<Process> start_node(const std::string& name, std::vector<std::string> more,
                                      const fs::path& checkpoint = kCheckpoint) {
    std::vector<std::string> argv{std::string(VQG_BINARY_DIR) + "/bin/grasp_node",
                                  "__name:=" + name,
                                  "_checkpoint:=" + checkpoint.string(),
                                  "image:=/" + name + "_in/image",
                                  "depth:=/" + name + "_in/depth",
                                  "camera_info:=/" + name + "_in/camera_info"};
    argv.insert(argv.end(), more.begin(), more.end());
    auto node = std::make_unique<Process>(argv, dir_ / (name + ".log"));
    return node;
  }
  // Waits for the live node's service, then connects publishers to its inputs.
  void connect_to(const std::string& name, Process& node) {
    ASSERT_TRUE(wait_until(
        [&] { return ros::service::exists("/" + name + "/plan_grasp", false) || !node.running(); },
        60.0));
    ASSERT_TRUE(node.running()) << node.log();
    colour_pub_ = nh_.advertise<sensor_msgs::Image>("/" + name + "_in/image", 5);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("/" + name + "_in/depth", 5);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/" + name + "_in/camera_info", 1, true);
    ASSERT_TRUE(wait_until(
        [&] { return colour_pub_.getNumSubscribers() > 0 && depth_pub_.getNumSubscribers() > 0; },
        30.0))
        << node.log();
  }
  std_msgs::Header header(int frame) const {
    std_msgs::Header h;
    h.seq = static_cast<std::uint32_t>(frame);
    h.stamp = ros::Time(100.0 + frame);
    h.frame_id = "camera_color_optical_frame";
    return h;
  }
  void publish_camera_info() {
    info_pub_.publish(camera_info_message(camera_, header(0)));
    ASSERT_TRUE(wait_until([&] { return info_pub_.getNumSubscribers() > 0; }, 30.0));
  }
  void publish(const sensor_msgs::Image& colour, const sensor_msgs::Image& depth) {
    colour_pub_.publish(colour);
    depth_pub_.publish(depth);
  }
  // A real frame: pcdXXXXr.png and its d.tiff.
  sensor_msgs::Image colour_of(const std::string& id, int frame) const {
    return image_message(cv::imread((cornell_dir() / ("pcd" + id + "r.png")).string()),
                         header(frame));
  }
  sensor_msgs::Image depth_of(const std::string& id, int frame) const {
    return image_message(data::read_depth_tiff(cornell_dir() / ("pcd" + id + "d.tiff")),
                         header(frame));
  }
  // plan_grasp's JSON for the image and depth files, with this test's mapping.
  Json plan_grasp(const fs::path& image, const fs::path& depth,
                  const fs::path& checkpoint = kCheckpoint) const {
    const vqgrasp::testing::ToolRun run =
        run_tool("plan_grasp", "--checkpoint " + quoted(checkpoint) + " --image " + quoted(image) +
                                   " --depth " + quoted(depth) + " --mapping " + quoted(mapping()) +
                                   " --arm left --json");
    EXPECT_FALSE(run.out.empty()) << run.err;
    return Json::parse(run.out);
  }
  static void expect_pose(const geometry_msgs::Pose& pose, const Json& target, double tolerance) {
    const Json& p = target["position"];
    const Json& q = target["orientation"];
    EXPECT_NEAR(pose.position.x, p[0].get<double>(), tolerance);
    EXPECT_NEAR(pose.position.y, p[1].get<double>(), tolerance);
    EXPECT_NEAR(pose.position.z, p[2].get<double>(), tolerance);
    const kinematics::Quaternion expected{q[0].get<double>(), q[1].get<double>(),
                                          q[2].get<double>(), q[3].get<double>()};
    EXPECT_LT(kinematics::rotation_angle_between(pose_of(pose).rotation,
                                                 kinematics::quaternion_to_rotation(expected)),
              tolerance);
  }

  // The node `name` with `checkpoint` on the shipped bag, offline: every frame's status and pose
  // as plan_grasp gives them for the frame's image and the depth the bag holds.
  void expect_bag_run_is_plan_grasps(const fs::path& checkpoint, const std::string& name) {
    const fs::path out = dir_ / (name + ".bag");
    const auto node = start_node(
        name,
        {"_mapping:=" + mapping().string(), "_exact_sync:=true", "_bag:=" + kBag.string(),
         "_bag_out:=" + out.string(), "image:=/camera/color/image_raw",
         "depth:=/camera/aligned_depth_to_color/image_raw",
         "camera_info:=/camera/color/camera_info"},
        checkpoint);
    ASSERT_EQ(node->wait_for_exit(120), 0) << node->log();
    EXPECT_NE(node->log().find("bag done: 3 frames processed"), std::string::npos) << node->log();
    // Each frame of the bag, as files for plan_grasp: the colour PNG and the depth the bag holds
    // (millimetres, as a driver's) as a float TIFF.
    rosbag::Bag in(kBag.string());
    std::vector<fs::path> images, depths;
    for (const rosbag::MessageInstance& m : rosbag::View(in)) {
      const auto image = m.instantiate<sensor_msgs::Image>();
      if (!image) continue;
      const bool is_depth = m.getTopic() == "/camera/aligned_depth_to_color/image_raw";
      const fs::path file =
          dir_ / ((is_depth ? "depth" : "colour") + std::to_string(image->header.seq) +
                  (is_depth ? ".tiff" : ".png"));
      ASSERT_TRUE(cv::imwrite(file.string(),
                              is_depth ? depth_image(*image, "d") : colour_image(*image, "c")));
      (is_depth ? depths : images).push_back(file);
    }
    ASSERT_EQ(images.size(), 3u);
    ASSERT_EQ(depths.size(), 3u);
    rosbag::Bag result(out.string());
    std::vector<std::string> statuses;
    std::vector<geometry_msgs::PoseStamped> poses;
    std::size_t trajectories = 0;
    for (const rosbag::MessageInstance& m : rosbag::View(result)) {
      if (m.getTopic() == "/" + name + "/status")
        statuses.push_back(m.instantiate<std_msgs::String>()->data);
      if (m.getTopic() == "/" + name + "/grasp_pose")
        poses.push_back(*m.instantiate<geometry_msgs::PoseStamped>());
      trajectories += m.getTopic() == "/" + name + "/trajectory";
    }
    ASSERT_EQ(statuses.size(), 3u);
    std::size_t pose = 0, planned = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const Json expected = plan_grasp(images[i], depths[i], checkpoint);
      EXPECT_EQ(statuses[i].substr(0, statuses[i].find(':')), expected["status"])
          << i << ": " << statuses[i];
      if (expected["target"].is_null() || expected["status"] == "below_table") continue;
      ASSERT_LT(pose, poses.size());
      EXPECT_EQ(poses[pose].header.seq, i);
      expect_pose(poses[pose++].pose, expected["target"], 1e-9);
      planned += expected["status"] == "planned";
    }
    EXPECT_EQ(pose, poses.size());
    EXPECT_EQ(trajectories, planned);
    EXPECT_GE(planned, 1u);
  }

  ros::NodeHandle nh_;
  kinematics::CameraModel camera_;
  ros::Publisher colour_pub_, depth_pub_, info_pub_;
};

TEST_F(GraspNodeTest, LivePoseAndPlanAreThoseOfPlanGrasp) {
  const auto node =
      start_node("grasp_live", {"_mapping:=" + mapping().string(), "_exact_sync:=true"});
  Inbox<geometry_msgs::PoseStamped> poses(nh_, "/grasp_live/grasp_pose");
  Inbox<std_msgs::String> status(nh_, "/grasp_live/status");
  Inbox<visualization_msgs::MarkerArray> markers(nh_, "/grasp_live/grasps");
  Inbox<sensor_msgs::Image> overlays(nh_, "/grasp_live/overlay");
  Inbox<trajectory_msgs::JointTrajectory> trajectories(nh_, "/grasp_live/trajectory");
  connect_to("grasp_live", *node);
  ASSERT_TRUE(wait_until(
      [&] {
        return status.connected() && poses.connected() && overlays.connected() &&
               markers.connected();
      },
      30));
  publish_camera_info();
  publish(colour_of("0100", 1), depth_of("0100", 1));
  ASSERT_TRUE(status.wait_for(1)) << node->log();
  EXPECT_EQ(status.messages()[0]->data, "planned");
  ASSERT_TRUE(poses.wait_for(1)) << node->log();
  const Json expected = plan_grasp(cornell_dir() / "pcd0100r.png", cornell_dir() / "pcd0100d.tiff");
  ASSERT_EQ(expected["status"], "planned") << expected["reason"];
  const geometry_msgs::PoseStamped& pose = *poses.messages()[0];
  EXPECT_EQ(pose.header.frame_id, "base");
  EXPECT_EQ(pose.header.stamp, header(1).stamp);
  expect_pose(pose.pose, expected["target"], 1e-9);
  // The rectangles, in the base frame, and the overlay of the image beside its maps.
  ASSERT_TRUE(markers.wait_for(1));
  const auto& m = markers.messages()[0]->markers;
  ASSERT_GE(m.size(), 2u);
  EXPECT_EQ(m[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(m[1].header.frame_id, "base");
  ASSERT_TRUE(overlays.wait_for(1));
  EXPECT_EQ(overlays.messages()[0]->width, 640u + 3 * 480);
  EXPECT_EQ(overlays.messages()[0]->height, 480u + grasp::kColourBarHeight);
  // The service returns the same plan as plan_grasp, and publishes its trajectory.
  vqgrasp_ros::PlanGrasp call;
  ASSERT_TRUE(ros::service::call("/grasp_live/plan_grasp", call));
  EXPECT_EQ(call.response.status, "planned");
  EXPECT_EQ(call.response.reason, "");
  expect_pose(call.response.grasp_pose.pose, expected["target"], 1e-9);
  const trajectory_msgs::JointTrajectory& t = call.response.trajectory;
  const Json& plan = expected["plan"];
  EXPECT_EQ(Json(t.joint_names), plan["joint_names"]);
  EXPECT_EQ(t.joint_names[0], "left_s0");
  ASSERT_EQ(t.points.size(), plan["waypoints"].size());
  ASSERT_EQ(call.response.gripper_closed.size(), t.points.size());
  const kinematics::ArmModel arm = kinematics::ArmModel::load(kinematics::Arm::kLeft);
  const double table_z = plan["table_z"].get<double>();
  int closed = 0;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const Json& w = plan["waypoints"][i];
    ASSERT_EQ(t.points[i].positions.size(), 7u);
    kinematics::JointVector q;
    for (int j = 0; j < 7; ++j) {
      q[j] = t.points[i].positions[static_cast<std::size_t>(j)];
      EXPECT_NEAR(q[j], w["joints"][static_cast<std::size_t>(j)].get<double>(), 1e-12);
    }
    EXPECT_NEAR(t.points[i].time_from_start.toSec(), w["time_s"].get<double>(), 1e-6);
    EXPECT_TRUE(arm.within_limits(q)) << i;
    EXPECT_GT(arm.forward(q, plan["frame"]).position.z(), table_z) << i;  // above the table
    EXPECT_EQ(call.response.gripper_closed[i], w["gripper"] == "closed");
    closed += call.response.gripper_closed[i];
  }
  EXPECT_GT(closed, 0);
  ASSERT_TRUE(trajectories.wait_for(1));
  EXPECT_EQ(trajectories.messages()[0]->points.size(), t.points.size());
  // ROS's own command line calls it through the generated Python module.
  const vqgrasp::testing::ToolRun cli = vqgrasp::testing::run_command(
      "PYTHONPATH=" + std::string(VQG_ROS_PYTHON_DIR) + " rosservice call /grasp_live/plan_grasp");
  EXPECT_EQ(cli.status, 0) << cli.err;
  EXPECT_NE(cli.out.find("status: \"planned\""), std::string::npos) << cli.out;
  EXPECT_NE(cli.out.find("- left_s0"), std::string::npos) << cli.out;
  EXPECT_TRUE(node->running());
}

TEST_F(GraspNodeTest, BadMessagesAreLoggedPublishNothingAndTheNodeGoesOn) {
  const auto node =
      start_node("grasp_bad", {"_mapping:=" + mapping().string(), "_exact_sync:=true"});
  Inbox<geometry_msgs::PoseStamped> poses(nh_, "/grasp_bad/grasp_pose");
  Inbox<std_msgs::String> status(nh_, "/grasp_bad/status");
  connect_to("grasp_bad", *node);
  ASSERT_TRUE(wait_until([&] { return status.connected() && poses.connected(); }, 30));
  // The node's n-th warning line (WARN goes to its stderr as well as /rosout), once it has come.
  const auto warning_for = [&](std::size_t n) {
    EXPECT_TRUE(status.wait_for(n)) << node->log();
    std::vector<std::string> warnings;
    EXPECT_TRUE(wait_until(
        [&] {
          warnings.clear();
          std::istringstream lines(node->log());
          for (std::string line; std::getline(lines, line);)
            if (line.find("[ WARN]") != std::string::npos) warnings.push_back(line);
          return warnings.size() >= n;
        },
        30))
        << node->log();
    return warnings.size() >= n ? warnings[n - 1] : std::string();
  };
  // 1. No camera_info yet.
  publish(colour_of("0100", 1), depth_of("0100", 1));
  std::string w = warning_for(1);
  EXPECT_NE(w.find("no camera_info on /grasp_bad_in/camera_info yet"), std::string::npos) << w;
  EXPECT_NE(w.find("refused (1 so far)"), std::string::npos) << w;
  ASSERT_GE(status.size(), 1u);
  EXPECT_EQ(status.messages()[0]->data.rfind("refused: ", 0), 0u);
  publish_camera_info();
  // 2. A colour image of a depth encoding.
  publish(depth_of("0100", 2), depth_of("0100", 2));
  w = warning_for(2);
  EXPECT_NE(w.find("/grasp_bad_in/image: an image of encoding '32FC1'"), std::string::npos) << w;
  // 3. An empty image.
  sensor_msgs::Image empty;
  empty.header = header(3);
  empty.encoding = "bgr8";
  publish(empty, depth_of("0100", 3));
  w = warning_for(3);
  EXPECT_NE(w.find("an empty image (0x0)"), std::string::npos) << w;
  // 4. Depth of another size.
  cv::Mat small(240, 320, CV_32FC1, cv::Scalar(0.7));
  publish(colour_of("0100", 4), image_message(small, header(4)));
  w = warning_for(4);
  EXPECT_NE(w.find("a depth image of 320x240 beside a colour image of 640x480"), std::string::npos)
      << w;
  EXPECT_EQ(poses.size(), 0u);  // nothing published for any of them
  // 5. A good frame still gives its pose.
  publish(colour_of("0100", 5), depth_of("0100", 5));
  ASSERT_TRUE(poses.wait_for(1)) << node->log();
  // The node publishes the pose before the status, and the two topics' connections keep no
  // order between them: the fifth status may come after the pose.
  ASSERT_TRUE(status.wait_for(5)) << node->log();
  EXPECT_EQ(status.messages()[4]->data, "planned");
  EXPECT_EQ(poses.size(), 1u);
  EXPECT_TRUE(node->running());
}

TEST_F(GraspNodeTest, SettingsItCannotUseStopItWithOneLineNamingThem) {
  // Each run is a node of its own name (parameters outlive a node on the parameter server);
  // "~/" in `what` stands for its private namespace.
  int runs = 0;
  const auto fails_with = [&](const std::vector<std::string>& argv, std::string what) {
    const std::string name = "grasp_settings" + std::to_string(++runs);
    std::vector<std::string> args{std::string(VQG_BINARY_DIR) + "/bin/grasp_node",
                                  "__name:=" + name};
    args.insert(args.end(), argv.begin(), argv.end());
    for (std::size_t at; (at = what.find("~/")) != std::string::npos;)
      what.replace(at, 2, "/" + name + "/");
    Process node(args, dir_ / (name + ".log"));
    EXPECT_EQ(node.wait_for_exit(60), 1) << node.log();
    EXPECT_NE(node.log().find(what), std::string::npos) << what << "\n" << node.log();
  };
  fails_with({}, "the parameter ~/checkpoint (the vqgrasp checkpoint to run) is not set");
  fails_with({"_checkpoint:=" + kCheckpoint.string()},
             "neither ~/mapping (a mapping YAML) nor ~/use_tf is set");
  fails_with({"_checkpoint:=/nowhere/model.safetensors", "_mapping:=" + mapping().string()},
             "/nowhere/model.safetensors");
  fails_with({"_checkpoint:=" + kCheckpoint.string(), "_mapping:=" + (dir_ / "none.yaml").string()},
             (dir_ / "none.yaml").string());
  fails_with(
      {"_checkpoint:=" + kCheckpoint.string(), "_mapping:=" + mapping().string(), "_arm:=middle"},
      "the parameter ~/arm is 'middle'; expected left or right");
  fails_with({"_checkpoint:=" + kCheckpoint.string(), "_mapping:=" + mapping().string(),
              "_min_quality:=high"},
             "the parameter ~/min_quality has the wrong type");
  fails_with({"_checkpoint:=" + kCheckpoint.string(), "_mapping:=" + mapping().string(),
              "_use_depth:=false"},
             "both ~/table_distance and ~/object_height are needed");
  fails_with({"_checkpoint:=" + kCheckpoint.string(), "_mapping:=" + mapping().string(),
              "_bag:=" + (dir_ / "missing.bag").string()},
             (dir_ / "missing.bag").string());
  const vqgrasp::testing::ToolRun version =
      vqgrasp::testing::run_command(std::string(VQG_BINARY_DIR) + "/bin/grasp_node --version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("grasp_node ", 0), 0u) << version.out;
}

TEST_F(GraspNodeTest, RunsOnTheShippedBagOfRealFrames) {
  expect_bag_run_is_plan_grasps(kCheckpoint, "grasp_bag");
}

// dougsm's released GG-CNN2, a depth network, imported: the node feeds it the bag's depth.
TEST_F(GraspNodeTest, RunsTheReleasedDepthNetworkOnTheBag) {
  const fs::path released = fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "dougsm_ggcnn" /
                            "ggcnn2_epoch_50_cornell_statedict.pt";
  if (!fs::exists(released)) GTEST_SKIP() << "no released GG-CNN2 at " << released;
  const fs::path imported = dir_ / "ggcnn2_released.safetensors";
  ASSERT_EQ(
      run_tool("import_checkpoint", "--model ggcnn2 " + quoted(released) + " " + quoted(imported))
          .status,
      0);
  expect_bag_run_is_plan_grasps(imported, "grasp_bag_depth");
}

TEST_F(GraspNodeTest, WithTfTheCamerasTransformReplacesTheMapping) {
  // tf2 holds base <- camera as the rigid mapping's rotation and translation.
  const auto rigid =
      std::get<kinematics::RigidMapping>(kinematics::load_mapping(mapping().string()));
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(0);
  t.header.frame_id = "base";
  t.child_frame_id = "camera_color_optical_frame";
  const kinematics::Quaternion q = kinematics::rotation_to_quaternion(rigid.rotation);
  t.transform.rotation.x = q.x;
  t.transform.rotation.y = q.y;
  t.transform.rotation.z = q.z;
  t.transform.rotation.w = q.w;
  t.transform.translation.x = rigid.translation.x();
  t.transform.translation.y = rigid.translation.y();
  t.transform.translation.z = rigid.translation.z();
  tf2_ros::StaticTransformBroadcaster broadcaster;
  broadcaster.sendTransform(t);
  const auto node = start_node("grasp_tf", {"_use_tf:=true", "_exact_sync:=true"});
  Inbox<geometry_msgs::PoseStamped> poses(nh_, "/grasp_tf/grasp_pose");
  connect_to("grasp_tf", *node);
  ASSERT_TRUE(wait_until([&] { return poses.connected(); }, 30));
  publish_camera_info();
  publish(colour_of("0100", 1), depth_of("0100", 1));
  ASSERT_TRUE(poses.wait_for(1)) << node->log();
  const Json expected = plan_grasp(cornell_dir() / "pcd0100r.png", cornell_dir() / "pcd0100d.tiff");
  // The same position; the orientation turned by the difference between the fit's own yaw
  // offset and the one the node takes from the camera's x axis in the base's xy plane.
  const geometry_msgs::Pose& pose = poses.messages()[0]->pose;
  const Json& p = expected["target"]["position"];
  EXPECT_NEAR(pose.position.x, p[0].get<double>(), 1e-9);
  EXPECT_NEAR(pose.position.y, p[1].get<double>(), 1e-9);
  EXPECT_NEAR(pose.position.z, p[2].get<double>(), 1e-9);
  const Json& o = expected["target"]["orientation"];
  const double turned = kinematics::rotation_angle_between(
      pose_of(pose).rotation,
      kinematics::quaternion_to_rotation(
          {o[0].get<double>(), o[1].get<double>(), o[2].get<double>(), o[3].get<double>()}));
  const double yaw_from_axis = std::atan2(rigid.rotation(1, 0), rigid.rotation(0, 0));
  EXPECT_NEAR(turned, std::abs(std::remainder(yaw_from_axis - rigid.yaw_offset, 2 * kPi)), 1e-9);
  EXPECT_LT(turned, 0.01);
}

}  // namespace
}  // namespace vqgrasp::rosnode
