// plan_grasp: from a camera image to Baxter joint motion in one call. Detects grasps exactly as
// predict_grasp does, takes the best one's depth from --depth (or a fixed table distance), maps it
// with a calibrated mapping and plans the safe grasp; prints the grasp, the target pose and the
// trajectory (text or --json), writes the joint waypoints with time stamps (--csv) and the chosen
// grasp over the image (--overlay). Exits 1 with the reason when no safe grasp can be planned.
#include <iostream>

#include "detection_cli.hpp"
#include "tool_app.hpp"
#include "vqgrasp/grasp/grasp_report.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/robot/plan_grasp.hpp"
#include "vqgrasp/robot/plan_report.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{"Detect the best grasp in a camera image and plan Baxter's safe grasp of it",
               "plan_grasp"};
  std::string image_path, camera, mapping, arm = "left", csv, overlay;
  tools::DetectionArgs args;
  robot::GraspPlanOptions options;
  bool json = false;
  app.add_option("--image", image_path, "the camera's colour image")
      ->required()
      ->check(CLI::ExistingFile);
  tools::add_detection_options(
      app, args,
      "depth image (float32 TIFF, metres along the optical axis): the grasp's depth is its "
      "median over the grasp's middle third (and depth models read it)");
  app.add_option("--camera", camera, "camera YAML (default: the shipped D435 at 640x480)");
  app.add_option("--mapping", mapping, "camera-to-robot mapping YAML from calibrate_mapping")
      ->required();
  app.add_option("--arm", arm, "left or right")->check(CLI::IsMember({"left", "right"}));
  app.add_option("--table-z", options.trajectory.table_z,
                 "the table's height in base (default: from the depth under the jaws)");
  auto* distance = app.add_option("--table-distance", options.table_distance_m,
                                  "without --depth: the camera's depth of the table (metres)");
  auto* height = app.add_option("--object-height", options.object_height_m,
                                "without --depth: the grasp centre's height above the table");
  distance->needs(height);
  height->needs(distance);
  app.add_option("--min-quality", options.min_quality,
                 "the best grasp's quality must exceed this (0.2)");
  app.add_option("--safe-height", options.trajectory.safe_height_m, "T above the table (0.20)");
  app.add_option("--depth-fraction", options.trajectory.depth_fraction,
                 "sd as a fraction of the object height (0.2)");
  app.add_option("--rate", options.trajectory.rate_hz, "waypoints per second (10)");
  app.add_option("--frame", options.trajectory.frame,
                 "tool frame planned for (default: <arm>_fingertip)");
  app.add_option("--csv", csv, "write the joint waypoints with time stamps here (CSV)");
  app.add_option("--overlay", overlay, "write the image with the chosen grasp and the maps (PNG)");
  app.add_flag("--json", json, "print one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    if (!args.depth.empty() && options.table_distance_m)
      throw UsageError("--table-distance and --object-height are for images without --depth");
    const detect::GraspDetector detector(tools::checkpoint_file(args.checkpoint));
    const robot::RobotSetup setup =
        robot::load_robot_setup(camera.empty() ? kinematics::default_camera_file() : camera,
                                mapping, kinematics::parse_arm(arm));
    const cv::Mat image = tools::read_colour_image(image_path);
    const cv::Mat depth = tools::read_depth_image(args);
    const robot::ImagePlan planned =
        robot::plan_grasp(setup, detector, image, depth, tools::detection_window(args), options);
    const robot::GraspPlanResult& result = planned.result;
    if (!overlay.empty()) {
      std::vector<grasp::GraspRectangle> chosen;
      if (result.grasp) chosen.push_back(result.grasp->grasp.as_rectangle());
      tools::write_overlay(overlay, image, chosen, planned.detection.maps);
    }
    if (!csv.empty()) write_text_atomically(csv, robot::waypoints_csv(setup.arm, result.plan));
    std::cout << (json ? robot::to_json(setup, result) + "\n" : robot::to_text(result));
    if (result.planned()) return 0;
    std::cerr << "plan_grasp: not planned (" << robot::to_string(result.status)
              << "): " << result.reason << "\n";
    return 1;
  });
}
