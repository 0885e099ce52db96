// Example: from a camera image to Baxter joint waypoints through vqgrasp::robot::plan_grasp.
//   plan_grasp CHECKPOINT IMAGE MAPPING [DEPTH_TIFF]
// detects the best grasp in IMAGE (640x480, the shipped RealSense D435 intrinsics), maps it with
// MAPPING (a YAML file from calibrate_mapping) and plans the left arm's safe grasp; prints one
// line per joint waypoint (time, phase, s0 ... w2 in radians). Without a depth image the table is
// taken to be 0.80 m from the camera and the grasp centre 0.05 m above it.
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <vqgrasp/data/depth.hpp>
#include <vqgrasp/detect/detector.hpp>
#include <vqgrasp/robot/plan_grasp.hpp>
#include <vqgrasp/support/error.hpp>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: plan_grasp CHECKPOINT IMAGE MAPPING [DEPTH_TIFF]\n";
    return 2;
  }
  namespace kin = vqgrasp::kinematics;
  try {
    const vqgrasp::detect::GraspDetector detector(argv[1]);
    const vqgrasp::robot::RobotSetup setup =
        vqgrasp::robot::load_robot_setup(kin::default_camera_file(), argv[3], kin::Arm::kLeft);
    const cv::Mat image = cv::imread(argv[2], cv::IMREAD_COLOR);
    if (image.empty()) {
      std::cerr << "cannot read " << argv[2] << "\n";
      return 1;
    }
    const cv::Mat depth = argc > 4 ? vqgrasp::data::read_depth_tiff(argv[4]) : cv::Mat();
    vqgrasp::robot::GraspPlanOptions options;
    if (depth.empty()) {
      options.table_distance_m = 0.80;
      options.object_height_m = 0.05;
    }
    // The detector's window is the image centre; the best grasp is planned.
    const vqgrasp::robot::ImagePlan planned =
        vqgrasp::robot::plan_grasp(setup, detector, image, depth, {}, options);
    const vqgrasp::robot::GraspPlanResult& result = planned.result;
    if (!result.planned()) {
      std::cout << "not planned (" << vqgrasp::robot::to_string(result.status)
                << "): " << result.reason << "\n";
      return 1;
    }
    for (const kin::Waypoint& w : result.plan.waypoints) {
      std::printf("%7.2f s %-8s", w.time_s, w.phase.c_str());
      for (int i = 0; i < 7; ++i) std::printf(" %8.4f", w.joints(i));
      std::printf("\n");
    }
    return 0;
  } catch (const vqgrasp::Error& e) {
    std::cerr << "plan_grasp: " << e.what() << "\n";
    return 1;
  }
}
