// simulate_grasp_chain: the simulated check of the whole chain (robot/chain_check.hpp) over
// synthetic tabletop scenes seen by the shipped D435 at a known pose: detector -> calibrated
// mapping -> IK -> FK, with the grasp-point and yaw errors per scene and their spread. Exits 1
// when the goal (medians <= 10 mm and 10 deg, 90 % of the scenes planned, limits and table kept) is
// not met.
#include <iostream>

#include "tool_app.hpp"
#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/robot/chain_check.hpp"
#include "vqgrasp/support/atomic_file.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{"Check the chain image -> detector -> mapping -> IK -> FK on simulated scenes",
               "simulate_grasp_chain"};
  robot::ChainCheckOptions options;
  std::string arm = "left", checkpoint, csv;
  bool known_table = false, json = false;
  app.add_option("--scenes", options.scenes, "how many scenes (50)")->check(tools::at_least(1));
  app.add_option("--seed", options.seed, "seed of the scenes (1)");
  app.add_option("--calibration-seed", options.calibration_seed,
                 "seed of the simulated calibration observations (1)");
  app.add_option("--mapping", options.mapping, "affine, rigid (default) or linear7x7")
      ->check(CLI::IsMember({"affine", "rigid", "linear7x7"}));
  app.add_option("--arm", arm, "left or right")->check(CLI::IsMember({"left", "right"}));
  app.add_flag("--known-table", known_table,
               "give the planner the table's height instead of reading it from the depth");
  app.add_option("--checkpoint", checkpoint,
                 "detect with this trained network instead of the ground-truth maps");
  app.add_option("--csv", csv, "write one row per scene here (CSV)");
  app.add_flag("--json", json, "print one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    options.arm = kinematics::parse_arm(arm);
    if (known_table) options.plan.trajectory.table_z = options.tabletop.rig.table_z;
    robot::ChainReport report;
    if (checkpoint.empty()) {
      report = robot::run_chain_check(options);
    } else {
      const detect::GraspDetector detector(checkpoint);
      report = robot::run_chain_check(
          options,
          [&](const robot::TabletopScene& scene) {
            return detect::detect_in_window(detector, scene.image, scene.depth);
          },
          "checkpoint " + checkpoint);
    }
    if (!csv.empty()) write_text_atomically(csv, robot::scenes_csv(report));
    std::cout << (json ? robot::to_json(report) + "\n" : robot::to_text(report));
    if (report.goal_met) return 0;
    std::cerr << "simulate_grasp_chain: the goal is not met (see the per-scene lines)\n";
    return 1;
  });
}
