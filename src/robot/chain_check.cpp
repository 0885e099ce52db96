// The simulated check: scenes, calibration, planning, and the scores of each planned grasp.
#include "vqgrasp/robot/chain_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "vqgrasp/kinematics/gripper.hpp"
#include "vqgrasp/kinematics/mapping_fit.hpp"
#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/robot/ground_truth_detection.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::robot {
namespace {
using Json = nlohmann::ordered_json;

kinematics::GraspMapping calibrated(const ChainCheckOptions& o, ChainReport& report) {
  const std::vector<kinematics::Observation> observations = kinematics::synthesize_observations(
      o.tabletop.rig, o.calibration_positions, o.calibration_seed);
  const kinematics::MappingFit fit = kinematics::fit_mappings(observations, std::nullopt, {});
  std::string names;
  for (const kinematics::MappingCandidate& c : fit.candidates) {
    if (c.name != o.mapping) {
      names += (names.empty() ? "" : ", ") + c.name;
      continue;
    }
    const kinematics::MappingResidual rms =
        kinematics::rms(kinematics::mapping_residuals(c.mapping, observations));
    report.calibration_rms_position_mm = 1e3 * rms.position_m;
    report.calibration_rms_orientation_deg = rad_to_deg(rms.orientation_rad);
    return c.mapping;
  }
  throw ValueError("chain check: unknown mapping '" + o.mapping + "' (known: " + names + ")");
}

// Linear interpolation between order statistics (numpy's default percentile).
double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

Spread spread(const std::vector<double>& values) {
  return {percentile(values, 0.5), percentile(values, 0.9), percentile(values, 1.0)};
}

void score(const RobotSetup& setup, const TabletopScene& scene, const GraspPlanResult& result,
           double depth_fraction, SceneOutcome& out) {
  const kinematics::ArmModel& arm = setup.arm;
  const std::string fingertip = std::string(kinematics::arm_name(arm.arm())) + "_fingertip";
  out.waypoints = static_cast<int>(result.plan.waypoints.size());
  out.within_limits = true;
  out.lowest_fingertip_z = std::numeric_limits<double>::infinity();
  const kinematics::Waypoint* closing = nullptr;
  for (const kinematics::Waypoint& w : result.plan.waypoints) {
    out.within_limits = out.within_limits && arm.within_limits(w.joints);
    out.lowest_fingertip_z =
        std::min(out.lowest_fingertip_z, arm.forward(w.joints, fingertip).position.z());
    if (closing == nullptr && w.phase == "close") closing = &w;
  }
  out.above_table = out.lowest_fingertip_z >= scene.table_z;
  if (closing == nullptr) throw ValueError("chain check: a plan without a close waypoint");
  // FK of the configuration the gripper closes in, against the nearest true grasp.
  const kinematics::Pose tool = arm.forward(closing->joints, result.plan.frame);
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene.grasps.size(); ++i) {
    const double d = (scene.grasps[i].pose.position - tool.position).head<2>().norm();
    if (d < nearest) {
      nearest = d;
      out.matched = static_cast<int>(i);
    }
  }
  const TrueGrasp& truth = scene.grasps[static_cast<std::size_t>(out.matched)];
  const Eigen::Vector3d point =
      truth.pose.position - Eigen::Vector3d(0, 0, depth_fraction * truth.object_height_m);
  out.position_error_mm = 1e3 * (tool.position - point).norm();
  out.yaw_error_deg = rad_to_deg(std::abs(kinematics::fold_grasp_angle(
      kinematics::closing_yaw(tool.rotation) - kinematics::grasp_angle_of(truth.pose.rotation))));
  out.height_error_mm = 1e3 * (result.object_height_m - truth.object_height_m);
  out.table_error_mm = 1e3 * (result.table_z - scene.table_z);
}

Json spread_json(const Spread& s) {
  return {{"median", s.median}, {"p90", s.p90}, {"max", s.max}};
}

}  // namespace

ChainReport run_chain_check(const ChainCheckOptions& options, const SceneDetector& detector,
                            const std::string& detector_name) {
  if (options.scenes < 1) throw ValueError("chain check: needs at least one scene");
  ChainReport report;
  report.options = options;
  report.detector = detector_name;
  RobotSetup setup{kinematics::load_camera(kinematics::default_camera_file()),
                   calibrated(options, report), kinematics::ArmModel::load(options.arm)};
  std::vector<double> positions, yaws;
  for (int i = 0; i < options.scenes; ++i) {
    const TabletopScene scene =
        render_tabletop_scene(setup.camera, options.tabletop, options.seed, i);
    const detect::Detection detection =
        detector ? detector(scene)
                 : ground_truth_detection(true_rectangles(scene), scene.image.size());
    const GraspPlanResult result = plan_grasp(setup, detection.grasps, scene.depth, options.plan);
    SceneOutcome out;
    out.index = i;
    out.objects = static_cast<int>(scene.objects.size());
    out.status = result.status;
    out.reason = result.reason;
    if (result.planned()) {
      score(setup, scene, result, options.plan.trajectory.depth_fraction, out);
      ++report.planned;
      positions.push_back(out.position_error_mm);
      yaws.push_back(out.yaw_error_deg);
      report.outside_limits += out.within_limits ? 0 : 1;
      report.below_table += out.above_table ? 0 : 1;
    }
    report.scenes.push_back(out);
  }
  report.position_mm = spread(positions);
  report.yaw_deg = spread(yaws);
  report.goal_met = report.planned >= options.goal_planned_share * options.scenes &&
                    report.position_mm.median <= options.goal_position_mm &&
                    report.yaw_deg.median <= options.goal_yaw_deg && report.outside_limits == 0 &&
                    report.below_table == 0;
  return report;
}

std::string to_json(const ChainReport& report) {
  const ChainCheckOptions& o = report.options;
  const kinematics::Rpy rpy = kinematics::rotation_to_rpy(o.tabletop.rig.camera_rotation);
  const Eigen::Vector3d& c = o.tabletop.rig.camera_position;
  Json scenes = Json::array();
  for (const SceneOutcome& s : report.scenes) {
    Json item{{"scene", s.index}, {"objects", s.objects}, {"status", to_string(s.status)}};
    if (s.status == PlanStatus::kPlanned) {
      item["matched_object"] = s.matched;
      item["position_error_mm"] = s.position_error_mm;
      item["yaw_error_deg"] = s.yaw_error_deg;
      item["height_error_mm"] = s.height_error_mm;
      item["table_error_mm"] = s.table_error_mm;
      item["within_limits"] = s.within_limits;
      item["lowest_fingertip_z"] = s.lowest_fingertip_z;
      item["above_table"] = s.above_table;
      item["waypoints"] = s.waypoints;
    } else {
      item["reason"] = s.reason;
    }
    scenes.push_back(item);
  }
  return Json{
      {"scenes", o.scenes},
      {"seed", o.seed},
      {"detector", report.detector},
      {"mapping", o.mapping},
      {"arm", kinematics::arm_name(o.arm)},
      {"camera", {{"position", {c.x(), c.y(), c.z()}}, {"rpy", {rpy.roll, rpy.pitch, rpy.yaw}}}},
      {"table_z", o.tabletop.rig.table_z},
      {"calibration",
       {{"observations", o.calibration_positions * static_cast<int>(o.tabletop.rig.angles.size())},
        {"seed", o.calibration_seed},
        {"rms_position_mm", report.calibration_rms_position_mm},
        {"rms_orientation_deg", report.calibration_rms_orientation_deg}}},
      {"summary",
       {{"planned", report.planned},
        {"position_error_mm", spread_json(report.position_mm)},
        {"yaw_error_deg", spread_json(report.yaw_deg)},
        {"outside_limits", report.outside_limits},
        {"below_table", report.below_table},
        {"goal_position_mm", o.goal_position_mm},
        {"goal_yaw_deg", o.goal_yaw_deg},
        {"goal_planned_share", o.goal_planned_share},
        {"goal_met", report.goal_met}}},
      {"per_scene", scenes}}
      .dump();
}

std::string to_text(const ChainReport& report) {
  const ChainCheckOptions& o = report.options;
  const Eigen::Vector3d& c = o.tabletop.rig.camera_position;
  char line[512];
  std::snprintf(line, sizeof line,
                "%d scenes (seed %llu), detector %s, mapping %s calibrated on %d observations "
                "(rms %.2f mm, %.2f deg), %s arm\ncamera at (%.3f, %.3f, %.3f) in base, table "
                "at z = %.3f m\nscene objects status       pos_mm  yaw_deg  limits  above\n",
                o.scenes, static_cast<unsigned long long>(o.seed), report.detector.c_str(),
                o.mapping.c_str(),
                o.calibration_positions * static_cast<int>(o.tabletop.rig.angles.size()),
                report.calibration_rms_position_mm, report.calibration_rms_orientation_deg,
                kinematics::arm_name(o.arm), c.x(), c.y(), c.z(), o.tabletop.rig.table_z);
  std::string text = line;
  for (const SceneOutcome& s : report.scenes) {
    if (s.status == PlanStatus::kPlanned)
      std::snprintf(line, sizeof line, "%5d %7d %-12s %6.2f %8.2f  %-6s  %s\n", s.index, s.objects,
                    to_string(s.status), s.position_error_mm, s.yaw_error_deg,
                    s.within_limits ? "yes" : "NO", s.above_table ? "yes" : "NO");
    else
      std::snprintf(line, sizeof line, "%5d %7d %-12s %s\n", s.index, s.objects,
                    to_string(s.status), s.reason.c_str());
    text += line;
  }
  std::snprintf(line, sizeof line,
                "planned %d of %d; grasp point error median %.2f mm (90%% %.2f, max %.2f); yaw "
                "error median %.2f deg (90%% %.2f, max %.2f); outside limits %d, below table %d; "
                "goal (medians <= %.0f mm and <= %.0f deg, >= %.0f%% planned, limits, table) %s\n",
                report.planned, o.scenes, report.position_mm.median, report.position_mm.p90,
                report.position_mm.max, report.yaw_deg.median, report.yaw_deg.p90,
                report.yaw_deg.max, report.outside_limits, report.below_table, o.goal_position_mm,
                o.goal_yaw_deg, 100 * o.goal_planned_share, report.goal_met ? "met" : "NOT met");
  return text + line;
}

std::string scenes_csv(const ChainReport& report) {
  std::string csv =
      "scene,objects,status,position_error_mm,yaw_error_deg,height_error_mm,table_error_mm,"
      "within_limits,lowest_fingertip_z,above_table,waypoints,reason\n";
  char line[256];
  for (const SceneOutcome& s : report.scenes) {
    std::snprintf(line, sizeof line, "%d,%d,%s,", s.index, s.objects, to_string(s.status));
    csv += line;
    if (s.status == PlanStatus::kPlanned) {
      std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.4f,%d,%.5f,%d,%d,", s.position_error_mm,
                    s.yaw_error_deg, s.height_error_mm, s.table_error_mm, s.within_limits ? 1 : 0,
                    s.lowest_fingertip_z, s.above_table ? 1 : 0, s.waypoints);
      csv += line;
    } else {
      csv += ",,,,,,,,";
    }
    std::string reason = s.reason;  // one field: no commas or quotes inside
    std::replace(reason.begin(), reason.end(), ',', ';');
    std::replace(reason.begin(), reason.end(), '"', '\'');
    csv += reason + "\n";
  }
  return csv;
}

}  // namespace vqgrasp::robot
