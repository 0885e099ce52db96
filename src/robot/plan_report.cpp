// JSON, text and CSV forms of a planned (or refused) grasp.
#include "vqgrasp/robot/plan_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "vqgrasp/grasp/grasp_report.hpp"
#include "vqgrasp/kinematics/arm_report.hpp"

namespace vqgrasp::robot {
namespace {
using Json = nlohmann::ordered_json;

bool mapped(const GraspPlanResult& result) {
  return result.depth_m > 0.0;
}

}  // namespace

std::string to_json(const RobotSetup& setup, const GraspPlanResult& result) {
  Json out{{"status", to_string(result.status)}, {"reason", result.reason}};
  out["grasp"] = result.grasp ? Json::parse(grasp::grasps_json({*result.grasp}))[0] : Json();
  out["depth_m"] = result.depth_m;
  out["depth_pixels"] = result.depth_pixels;
  out["table_z"] = result.table_z;
  out["object_height_m"] = result.object_height_m;
  Json target;
  if (mapped(result)) {
    const kinematics::Pose& pose = result.target.pose;
    const kinematics::Quaternion q = pose.quaternion();
    target = {{"position", {pose.position.x(), pose.position.y(), pose.position.z()}},
              {"orientation", {q.x, q.y, q.z, q.w}},
              {"opening_m", result.target.opening_m}};
  }
  out["target"] = target;
  out["plan"] =
      result.planned()
          ? Json::parse(kinematics::plan_json(setup.arm, kinematics::mapping_kind(setup.mapping),
                                              result.target, result.plan))
          : Json();
  return out.dump();
}

std::string to_text(const GraspPlanResult& result) {
  std::string text = result.grasp ? "image grasp " + grasp::grasps_text({*result.grasp}) : "";
  if (mapped(result)) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "depth %.4f m (%s), table z %.4f m, grasp centre %.4f m above it\n",
                  result.depth_m,
                  result.depth_pixels > 0
                      ? ("median of " + std::to_string(result.depth_pixels) + " pixels").c_str()
                      : "the table distance",
                  result.table_z, result.object_height_m);
    text += line;
  }
  if (result.planned()) return text + kinematics::plan_text(result.target, result.plan);
  return text + "not planned (" + to_string(result.status) + "): " + result.reason + "\n";
}

std::string waypoints_csv(const kinematics::ArmModel& arm, const kinematics::GraspPlan& plan) {
  std::string csv = "time_s,phase,gripper";
  for (const std::string& name : arm.joint_names()) csv += "," + name;
  csv += ",x,y,z\n";
  char field[64];
  for (const kinematics::Waypoint& w : plan.waypoints) {
    std::snprintf(field, sizeof field, "%.3f", w.time_s);
    csv += field;
    csv += "," + w.phase + (w.gripper_closed ? ",closed" : ",open");
    for (int i = 0; i < 7; ++i) {
      std::snprintf(field, sizeof field, ",%.6f", w.joints(i));
      csv += field;
    }
    for (int i = 0; i < 3; ++i) {
      std::snprintf(field, sizeof field, ",%.6f", w.pose.position(i));
      csv += field;
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace vqgrasp::robot
