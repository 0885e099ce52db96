// What baxter_kinematics prints for fk, ik and plan: each result as one compact JSON object or
// as text (fixed-point numbers, one line per joint or waypoint).
#pragma once

#include <string>

#include "vqgrasp/kinematics/baxter_model.hpp"
#include "vqgrasp/kinematics/grasp_target.hpp"
#include "vqgrasp/kinematics/pose.hpp"
#include "vqgrasp/kinematics/trajectory.hpp"

namespace vqgrasp::kinematics {

/// {"position", "orientation" [qx, qy, qz, qw], "arm", "frame", "joints", "within_limits"}.
std::string fk_json(const ArmModel& model, const std::string& frame, const JointVector& joints,
                    const Pose& pose);
/// "frame ... in base", then position, orientation and roll-pitch-yaw lines.
std::string fk_text(const std::string& frame, const Pose& pose);

/// An IK solution and how far the pose it reaches is from the target.
struct IkReport {
  JointVector joints;
  double position_error_m = 0.0;
  double orientation_error_deg = 0.0;
};

/// Measures `joints` (a solution for `target` in `frame`) against the target.
IkReport ik_report(const ArmModel& model, const Pose& target, const std::string& frame,
                   const JointVector& joints);
/// {"arm", "frame", "joint_names", "joints", "position_error_m", "orientation_error_deg"}.
std::string ik_json(const ArmModel& model, const std::string& frame, const IkReport& report);
/// One "name value" line per joint, then the errors.
std::string ik_text(const ArmModel& model, const IkReport& report);

/// {"arm", "frame", "mapping", "joint_names", "grasp" {pose, "opening_m"}, "table_z", "safe_z",
///  "grasp_z", "waypoints": [{pose, "time_s", "phase", "joints", "gripper"}]}.
std::string plan_json(const ArmModel& model, const std::string& mapping_kind,
                      const RobotGrasp& grasp, const GraspPlan& plan);
/// The grasp, the heights, then one "time_s phase gripper x y z | joints" line per waypoint.
std::string plan_text(const RobotGrasp& grasp, const GraspPlan& plan);

}  // namespace vqgrasp::kinematics
