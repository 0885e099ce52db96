// Orientation conversions in ROS tf's static 'sxyz' convention (R = Rz(yaw) Ry(pitch) Rx(roll)),
// quaternions stored x, y, z, w, and the top-down grasp orientation (pi, 0, theta) of the paper.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vqgrasp::kinematics {

/// Roll, pitch, yaw in radians (static axes x, y, z).
struct Rpy {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

/// A unit quaternion in ROS order.
struct Quaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};

Eigen::Matrix3d rpy_to_rotation(const Rpy& rpy);
/// tf's euler_from_matrix(R, 'sxyz'), including its gimbal-lock branch (yaw = 0 there).
Rpy rotation_to_rpy(const Eigen::Matrix3d& rotation);

/// Requires a non-zero quaternion; it is normalised first.
Eigen::Matrix3d quaternion_to_rotation(const Quaternion& q);
/// The canonical quaternion of a rotation (see canonical()).
Quaternion rotation_to_quaternion(const Eigen::Matrix3d& rotation);

Quaternion rpy_to_quaternion(const Rpy& rpy);
Rpy quaternion_to_rpy(const Quaternion& q);

/// q normalised, and of the two signs the one with w > 0 (when w is 0: the first non-zero of x,
/// y, z positive). Throws ValueError for a zero or non-finite quaternion.
Quaternion canonical(const Quaternion& q);

/// Angle of the rotation between a and b, in [0, pi].
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// A parallel-jaw grasp is the same after a half turn: theta folded into (-pi/2, pi/2].
double fold_grasp_angle(double theta);

/// The paper's top-down grasp orientation rpy (pi, 0, theta) with theta folded, as a rotation.
Eigen::Matrix3d grasp_rotation(double theta);

/// The yaw of a rotation's x axis in the horizontal plane (theta of a (pi, 0, theta) rotation),
/// folded like fold_grasp_angle.
double grasp_angle_of(const Eigen::Matrix3d& rotation);

/// Rotation angle between two grasp orientations, a half turn about b's own z axis counting as
/// no difference (the jaws are symmetric). In [0, pi].
double grasp_orientation_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace vqgrasp::kinematics
