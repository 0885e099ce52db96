// bench_grasp_node: what the grasp node sustains on this machine. It starts a roscore of its own
// and the node (approximate synchronisation, depth on, as a RealSense set-up runs it), then
// (1) floods it with real Cornell frames (colour + depth) at --flood-rate for --seconds: the
// frames it completes per second is its sustained rate, the rest are dropped by its queues;
// (2) sends frames at 70 % of that rate: the time from publishing a frame to its grasp pose
// arriving is the frame-to-pose latency. Both are reported beside the baseline measured in the
// same run: robot::plan_grasp on the same frames in this process, without ROS (what the node does
// per frame), so that a ratio says what ROS costs on top. --json: one JSON object on stdout.
#include <geometry_msgs/PoseStamped.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "ros_session.hpp"
#include "tool_app.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/rigid_mapping.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"
#include "vqgrasp/robot/plan_grasp.hpp"
#include "vqgrasp/rosnode/message_conversions.hpp"
#include "vqgrasp/support/error.hpp"

using namespace vqgrasp;
using rosnode::testing::Inbox;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Frame {
  cv::Mat bgr, depth;
};

// Publishes frames (cycling) at `rate` for `seconds`, each with a fresh stamp; returns when each
// was sent, by stamp.
std::map<ros::Time, Clock::time_point> send(ros::Publisher& colour, ros::Publisher& depth,
                                            const std::vector<Frame>& frames, double rate,
                                            double seconds, int& next_seq) {
  std::map<ros::Time, Clock::time_point> sent;
  const auto start = Clock::now();
  for (int i = 0; seconds_between(start, Clock::now()) < seconds; ++i) {
    const Frame& f = frames[static_cast<std::size_t>(i) % frames.size()];
    std_msgs::Header h;
    h.seq = static_cast<std::uint32_t>(next_seq);
    h.stamp = ros::Time(1000.0 + 0.001 * next_seq++);
    h.frame_id = "camera_color_optical_frame";
    const sensor_msgs::Image c = rosnode::image_message(f.bgr, h),
                             d = rosnode::image_message(f.depth, h);
    sent[h.stamp] = Clock::now();
    colour.publish(c);
    depth.publish(d);
    std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>((i + 1) / rate)));
  }
  return sent;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The grasp node's sustained frame rate and frame-to-pose latency",
               "bench_grasp_node"};
  std::string checkpoint;
  std::vector<std::string> images;
  double seconds = 10.0, flood_rate = 30.0;
  bool json = false;
  app.add_option("--checkpoint", checkpoint, "the model the node runs")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("images", images, "Cornell pcdXXXXr.png frames (each with its d.tiff)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--seconds", seconds, "length of each phase (10)");
  app.add_option("--flood-rate", flood_rate, "frames per second of the first phase (30)");
  app.add_flag("--json", json, "one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("bench_grasp_node_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    // The synthetic rig's mapping, its camera raised 0.4 m to Cornell's height.
    kinematics::SyntheticScene scene;
    scene.camera_position.z() += 0.4;
    const std::string mapping = (dir / "mapping.yaml").string();
    kinematics::save_mapping(
        kinematics::fit_rigid_mapping(kinematics::synthesize_observations(scene, 10, 1)), mapping);
    std::vector<Frame> frames;
    for (const std::string& image : images) {
      Frame f{cv::imread(image), {}};
      if (f.bgr.empty()) throw FileError(image, "not a readable image");
      f.depth = data::read_depth_tiff(image.substr(0, image.size() - 5) + "d.tiff");
      frames.push_back(f);
    }
    // The baseline: the node's per-frame work in this process.
    const detect::GraspDetector detector(checkpoint);
    const robot::RobotSetup setup =
        robot::load_robot_setup(kinematics::default_camera_file(), mapping, kinematics::Arm::kLeft);
    std::vector<double> direct;
    robot::plan_grasp(setup, detector, frames[0].bgr, frames[0].depth);  // warm-up, not timed
    for (int i = 0; i < std::max(5, 3 * static_cast<int>(frames.size())); ++i) {
      const Frame& f = frames[static_cast<std::size_t>(i) % frames.size()];
      const auto t0 = Clock::now();
      robot::plan_grasp(setup, detector, f.bgr, f.depth);
      direct.push_back(seconds_between(t0, Clock::now()));
    }
    const double baseline_s = quantile(direct, 0.5);

    rosnode::testing::RosSession session(dir / "ros_home", "bench_grasp_node");
    ros::NodeHandle nh;
    rosnode::testing::Process node(
        {std::string(VQG_BINARY_DIR) + "/bin/grasp_node", "__name:=grasp_bench",
         "_checkpoint:=" + checkpoint, "_mapping:=" + mapping, "image:=/bench/image",
         "depth:=/bench/depth", "camera_info:=/bench/camera_info"},
        dir / "node.log");
    Inbox<geometry_msgs::PoseStamped> poses(nh, "/grasp_bench/grasp_pose");
    Inbox<std_msgs::String> status(nh, "/grasp_bench/status");
    ros::Publisher colour = nh.advertise<sensor_msgs::Image>("/bench/image", 5);
    ros::Publisher depth = nh.advertise<sensor_msgs::Image>("/bench/depth", 5);
    ros::Publisher info = nh.advertise<sensor_msgs::CameraInfo>("/bench/camera_info", 1, true);
    std_msgs::Header h;
    h.frame_id = "camera_color_optical_frame";
    info.publish(rosnode::camera_info_message(setup.camera, h));
    if (!rosnode::testing::wait_until(
            [&] {
              return colour.getNumSubscribers() > 0 && depth.getNumSubscribers() > 0 &&
                     info.getNumSubscribers() > 0 && poses.connected() && status.connected();
            },
            60.0))
      throw Error("the node did not connect:\n" + node.log());
    int seq = 0;
    // (1) Flood: what it completes per second.
    const std::size_t before = status.size();
    const auto flood_start = Clock::now();
    const auto flooded = send(colour, depth, frames, flood_rate, seconds, seq);
    std::this_thread::sleep_for(std::chrono::seconds(2));  // let the last ones finish
    const auto arrivals = status.arrivals();
    std::size_t done = 0;
    Clock::time_point last = flood_start;
    for (std::size_t i = before; i < arrivals.size(); ++i)
      ++done, last = std::max(last, arrivals[i]);
    const double sustained = done / std::max(seconds_between(flood_start, last), 1e-9);
    // (2) Latency at 70 % of that rate.
    const double rate = std::max(0.7 * sustained, 0.2);
    const std::size_t poses_before = poses.size();
    const auto sent = send(colour, depth, frames, rate, seconds, seq);
    std::this_thread::sleep_for(std::chrono::duration<double>(2.0 + 2.0 / rate));
    std::vector<double> latency;
    const auto pose_messages = poses.messages();
    const auto pose_arrivals = poses.arrivals();
    for (std::size_t i = poses_before; i < pose_messages.size(); ++i) {
      const auto it = sent.find(pose_messages[i]->header.stamp);
      if (it != sent.end()) latency.push_back(seconds_between(it->second, pose_arrivals[i]));
    }
    std::filesystem::remove_all(dir);
    nlohmann::ordered_json out{{"baseline_plan_ms", 1e3 * baseline_s},
                               {"flood_rate_hz", flood_rate},
                               {"frames_sent", flooded.size()},
                               {"frames_completed", done},
                               {"sustained_rate_hz", sustained},
                               {"sustained_vs_baseline", sustained * baseline_s},
                               {"latency_rate_hz", rate},
                               {"latency_frames", latency.size()},
                               {"latency_frames_sent", sent.size()},
                               {"latency_median_ms", 1e3 * quantile(latency, 0.5)},
                               {"latency_p90_ms", 1e3 * quantile(latency, 0.9)},
                               {"latency_vs_baseline", quantile(latency, 0.5) / baseline_s}};
    if (json) {
      std::cout << out.dump() << "\n";
    } else {
      std::printf("baseline: plan_grasp in-process %.1f ms a frame\n", 1e3 * baseline_s);
      std::printf("sustained: %.2f frames/s (%zu of %zu sent at %.0f Hz; %.2f x 1/baseline)\n",
                  sustained, done, flooded.size(), flood_rate, sustained * baseline_s);
      std::printf(
          "latency at %.2f Hz: median %.1f ms, p90 %.1f ms over %zu frames (%.2f x baseline)\n",
          rate, 1e3 * quantile(latency, 0.5), 1e3 * quantile(latency, 0.9), latency.size(),
          quantile(latency, 0.5) / baseline_s);
    }
    return 0;
  });
}
