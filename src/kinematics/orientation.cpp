// Orientation conversions (tf 'sxyz' Euler angles, quaternions, matrices) and grasp angles.
#include "vqgrasp/kinematics/orientation.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {

Eigen::Matrix3d rpy_to_rotation(const Rpy& rpy) {
  return (Eigen::AngleAxisd(rpy.yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Rpy rotation_to_rpy(const Eigen::Matrix3d& r) {
  const double cy = std::hypot(r(0, 0), r(1, 0));
  Rpy rpy;
  if (cy > 4.0 * std::numeric_limits<double>::epsilon()) {
    rpy.roll = std::atan2(r(2, 1), r(2, 2));
    rpy.pitch = std::atan2(-r(2, 0), cy);
    rpy.yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    rpy.roll = std::atan2(-r(1, 2), r(1, 1));
    rpy.pitch = std::atan2(-r(2, 0), cy);
    rpy.yaw = 0.0;
  }
  return rpy;
}

Quaternion canonical(const Quaternion& q) {
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(norm) || norm < 1e-12)
    throw ValueError("quaternion (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ", " +
                     std::to_string(q.z) + ", " + std::to_string(q.w) + ") is zero or not finite");
  Quaternion out{q.x / norm, q.y / norm, q.z / norm, q.w / norm};
  constexpr double kTie = 1e-12;
  double sign_source = out.w;
  if (std::abs(out.w) <= kTie) {
    for (double c : {out.x, out.y, out.z}) {
      if (std::abs(c) > kTie) {
        sign_source = c;
        break;
      }
    }
  }
  if (sign_source < 0.0) out = Quaternion{-out.x, -out.y, -out.z, -out.w};
  return out;
}

Eigen::Matrix3d quaternion_to_rotation(const Quaternion& q) {
  const Quaternion n = canonical(q);
  return Eigen::Quaterniond(n.w, n.x, n.y, n.z).toRotationMatrix();
}

Quaternion rotation_to_quaternion(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return canonical(Quaternion{q.x(), q.y(), q.z(), q.w()});
}

Quaternion rpy_to_quaternion(const Rpy& rpy) {
  return rotation_to_quaternion(rpy_to_rotation(rpy));
}

Rpy quaternion_to_rpy(const Quaternion& q) {
  return rotation_to_rpy(quaternion_to_rotation(q));
}

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

double fold_grasp_angle(double theta) {
  double folded = std::remainder(theta, kPi);  // in [-pi/2, pi/2]
  if (folded <= -kPi / 2) folded += kPi;
  return folded;
}

Eigen::Matrix3d grasp_rotation(double theta) {
  return rpy_to_rotation(Rpy{kPi, 0.0, fold_grasp_angle(theta)});
}

double grasp_angle_of(const Eigen::Matrix3d& rotation) {
  return fold_grasp_angle(std::atan2(rotation(1, 0), rotation(0, 0)));
}

double grasp_orientation_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d half_turn =
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return std::min(rotation_angle_between(a, b), rotation_angle_between(a, b * half_turn));
}

}  // namespace vqgrasp::kinematics
