// What plan_grasp prints: the result of robot::plan_grasp as one JSON object or as text (the
// image grasp, the depth and table it used, the target pose and the waypoints, or the status and
// its reason), and the joint waypoints as CSV with their time stamps.
#pragma once

#include <string>

#include "vqgrasp/robot/plan_grasp.hpp"

namespace vqgrasp::robot {

/// {"status", "reason", "grasp" (predict_grasp's fields, or null), "depth_m", "depth_pixels",
///  "table_z", "object_height_m", "target" ({"position", "orientation", "opening_m"} or null),
///  "plan" (baxter_kinematics plan's object, or null)}, compact.
std::string to_json(const RobotSetup& setup, const GraspPlanResult& result);

/// The grasp line, then baxter_kinematics plan's text, or "not planned (status): reason".
std::string to_text(const GraspPlanResult& result);

/// "time_s,phase,gripper,<arm>_s0,...,<arm>_w2,x,y,z" and one row per waypoint (joints in
/// radians, the tool frame's position in metres); only the header for an empty plan.
std::string waypoints_csv(const kinematics::ArmModel& arm, const kinematics::GraspPlan& plan);

}  // namespace vqgrasp::robot
