// The simulated check of the whole chain: simulated tabletop scenes (tabletop_scene.hpp) ->
// a detector (the ground-truth maps by default, or a trained network) -> robot::plan_grasp with a
// mapping calibrated from simulated observations of the same camera -> FK of the planned grasp
// configuration, scored per scene against the object's true grasp: distance of the grasp point
// (between the fingertips, at the planned depth below the top) and error of the jaws' closing
// direction; every waypoint within the joint limits and the fingertips never below the table.
// As JSON, text and a per-scene CSV.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vqgrasp/robot/plan_grasp.hpp"
#include "vqgrasp/robot/tabletop_scene.hpp"

namespace vqgrasp::robot {

struct ChainCheckOptions {
  int scenes = 50;
  std::uint64_t seed = 1;
  TabletopOptions tabletop;
  /// Calibration: this many grasp positions x the rig's 4 angles (the paper's 10 x 4), with the
  /// rig's observation noise (2 mm per coordinate, 0.01 rad).
  int calibration_positions = 10;
  std::uint64_t calibration_seed = 1;
  std::string mapping = "rigid";  ///< "affine", "rigid" or "linear7x7" (the paper's 7x7)
  kinematics::Arm arm = kinematics::Arm::kLeft;
  GraspPlanOptions plan;  ///< the table from the depth at the jaws unless trajectory.table_z
  double goal_position_mm = 10.0;
  double goal_yaw_deg = 10.0;
  /// Goal: at least this share of the scenes planned (a box can stand where the arm cannot
  /// reach it pointing down; plan_grasp then refuses, and the scene is reported).
  double goal_planned_share = 0.9;
};

/// A detector for the check: the detection of one scene's image (and depth).
using SceneDetector = std::function<detect::Detection(const TabletopScene&)>;

struct SceneOutcome {
  int index = 0;
  int objects = 0;
  PlanStatus status = PlanStatus::kNoGrasp;
  std::string reason;
  int matched = -1;                 ///< the object whose true grasp is nearest the grasp point
  double position_error_mm = 0.0;   ///< grasp point to that object's true grasp point
  double yaw_error_deg = 0.0;       ///< closing direction, modulo a half turn
  double height_error_mm = 0.0;     ///< estimated minus true object height
  double table_error_mm = 0.0;      ///< estimated minus true table height
  bool within_limits = false;       ///< every waypoint
  double lowest_fingertip_z = 0.0;  ///< over the waypoints, base frame
  bool above_table = false;         ///< lowest_fingertip_z >= the table
  int waypoints = 0;
};

struct Spread {
  double median = 0.0, p90 = 0.0, max = 0.0;
};

struct ChainReport {
  ChainCheckOptions options;
  std::string detector;  ///< "ground_truth_maps" or what the caller named its detector
  double calibration_rms_position_mm = 0.0;
  double calibration_rms_orientation_deg = 0.0;
  std::vector<SceneOutcome> scenes;
  int planned = 0;
  Spread position_mm, yaw_deg;  ///< over the planned scenes
  int outside_limits = 0;       ///< planned scenes with a waypoint outside the joint limits
  int below_table = 0;          ///< planned scenes whose fingertips go below the table
  /// At least goal_planned_share of the scenes planned, both medians within the goals, no
  /// waypoint of a planned scene outside the limits or below the table.
  bool goal_met = false;
};

/// Runs the check. Without `detector`, the ground-truth maps (ground_truth_detection) with the
/// default window; `detector_name` names the detector in the report. ValueError for an unknown
/// mapping name or options that do not fit.
ChainReport run_chain_check(const ChainCheckOptions& options, const SceneDetector& detector = {},
                            const std::string& detector_name = "ground_truth_maps");

/// {"scenes", "seed", "detector", "mapping", "arm", "camera" {"position", "rpy"}, "table_z",
///  "calibration" {...}, "summary" {...}, "per_scene": [...]}, compact.
std::string to_json(const ChainReport& report);
/// The set-up, one line per scene (failures with their reason), then the summary.
std::string to_text(const ChainReport& report);
/// "scene,objects,status,position_error_mm,yaw_error_deg,...,reason" per scene.
std::string scenes_csv(const ChainReport& report);

}  // namespace vqgrasp::robot
