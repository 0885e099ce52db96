// The paper's safe grasp as joint-space waypoints: from home (neutral) go to and keep the safe
// height T above the table, move above the grasp centre, turn so that the jaws close along the
// grasp's closing direction (gripper.hpp), descend to sd (a fraction of the object height) below
// the object's top, close, lift back to T, return.
// A home below T first rises straight up to T (and comes back down at the end); from a home
// above T the straight line to the point above the grasp never goes below T.
// Each Cartesian segment is sampled at a rate and solved by IK warm-started from the previous
// sample; every sample is within the joint limits and a maximum joint step of the previous one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vqgrasp/kinematics/ik.hpp"

namespace vqgrasp::kinematics {

struct PlanOptions {
  double safe_height_m = 0.20;       ///< T above the table
  double depth_fraction = 0.20;      ///< sd = depth_fraction * object height
  std::optional<double> table_z;     ///< default: grasp centre z - object height
  double rate_hz = 10.0;             ///< samples per second along each segment
  double linear_speed = 0.10;        ///< m/s
  double angular_speed = 0.50;       ///< rad/s
  double close_seconds = 1.0;        ///< dwell while the gripper closes
  double max_joint_step_rad = 0.25;  ///< between consecutive samples, any joint
  std::string frame;                 ///< tool frame; default the arm's _gripper
  IkOptions ik;
};

struct Waypoint {
  double time_s = 0.0;
  std::string phase;  ///< home, [raise], above, turn, descend, close, lift, return, [home]
  JointVector joints;
  Pose pose;  ///< of the tool frame (FK of joints)
  bool gripper_closed = false;
};

struct GraspPlan {
  std::string frame;
  double table_z = 0.0, safe_z = 0.0, grasp_z = 0.0;
  std::vector<Waypoint> waypoints;
};

/// `grasp` is the grasp centre on the object's top (base frame, top-down orientation from the
/// mapping, its x axis the closing direction); `object_height` in metres (> 0). Throws ValueError
/// when the options do not fit, and PlanError (plan_error.hpp) when the grasp is below the table,
/// a sample has no IK solution or would need a joint step above the maximum.
GraspPlan plan_grasp(const ArmModel& model, const Pose& grasp, double object_height,
                     const PlanOptions& options = {});

}  // namespace vqgrasp::kinematics
