// The camera-to-robot fit a careful user would choose instead of the paper's T_m: a rotation and
// translation of the positions by Umeyama/Kabsch, and one yaw offset for the grasp angle theta
// of the (pi, 0, theta) orientations (estimated modulo pi, since the jaws are symmetric).
#pragma once

#include <vector>

#include "vqgrasp/kinematics/observations.hpp"

namespace vqgrasp::kinematics {

struct RigidMapping {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< robot <- camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double yaw_offset = 0.0;  ///< robot grasp angle = camera grasp angle + yaw_offset (radians)

  /// Position rotated and translated; orientation (pi, 0, theta_camera + yaw_offset).
  Vector7d apply(const Vector7d& camera) const;
};

/// Requires at least 3 observations whose camera positions are not collinear (ValueError).
RigidMapping fit_rigid_mapping(const std::vector<Observation>& observations);

}  // namespace vqgrasp::kinematics
