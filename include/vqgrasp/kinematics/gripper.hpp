// Baxter's electric gripper as the planner sees it: its jaws close along the tool frame's y axis
// (the URDF's prismatic finger joints slide along y of <arm>_gripper_base, which has the hand's
// orientation), so a top-down tool grasps a (pi, 0, theta) grasp, whose x axis is the closing
// direction, when the tool's yaw is theta plus a quarter turn.
#pragma once

#include <Eigen/Core>

#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {

/// Yaw of the closing axis (y) in the tool frame: a tool of yaw t closes along yaw t - this.
inline constexpr double kClosingAxisYaw = kPi / 2;

/// The yaw of a tool rotation's closing (y) axis in the horizontal plane, folded into
/// (-pi/2, pi/2] like fold_grasp_angle: the grasp angle theta the tool closes across.
double closing_yaw(const Eigen::Matrix3d& tool_rotation);

}  // namespace vqgrasp::kinematics
