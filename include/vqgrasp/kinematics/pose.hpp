// A rigid pose (position in metres + rotation) and its 7-vector form (x, y, z, qx, qy, qz, qw)
// used by the paper's mapping. Members are non-vectorisable Eigen types (no alignment rules).
#pragma once

#include <Eigen/Core>

#include "vqgrasp/kinematics/orientation.hpp"

namespace vqgrasp::kinematics {

/// (x, y, z, qx, qy, qz, qw): 56 bytes, so Eigen gives it no special alignment.
using Vector7d = Eigen::Matrix<double, 7, 1>;

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();

  Quaternion quaternion() const { return rotation_to_quaternion(rotation); }
  /// This pose followed by `local` expressed in this pose's frame.
  Pose operator*(const Pose& local) const {
    return Pose{position + rotation * local.position, rotation * local.rotation};
  }
};

Pose make_pose(const Eigen::Vector3d& position, const Quaternion& q);

/// Position then the canonical quaternion.
Vector7d to_vector7(const Pose& pose);
/// The quaternion part is re-normalised (ValueError if it is zero).
Pose from_vector7(const Vector7d& v);

}  // namespace vqgrasp::kinematics
