// Euler 'sxyz' / quaternion / matrix conversions against tf's published values and each other,
// the grasp angle folding and the symmetric grasp orientation error.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vqgrasp/kinematics/pose.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {
namespace {

TEST(Orientation, MatchesTfQuaternionFromEuler) {
  // tf.transformations.quaternion_from_euler(0.1, 0.2, 0.3) (axes 'sxyz').
  const Quaternion q = rpy_to_quaternion(Rpy{0.1, 0.2, 0.3});
  EXPECT_NEAR(q.x, 0.0342707985, 1e-9);
  EXPECT_NEAR(q.y, 0.1060205103, 1e-9);
  EXPECT_NEAR(q.z, 0.1435721750, 1e-9);
  EXPECT_NEAR(q.w, 0.9833474432, 1e-9);
}

TEST(Orientation, GraspOrientationIsPiZeroTheta) {
  for (double theta : {-1.2, -0.3, 0.0, 0.7, 1.5}) {
    const Quaternion q = rotation_to_quaternion(grasp_rotation(theta));
    EXPECT_NEAR(q.x, std::cos(theta / 2), 1e-12);
    EXPECT_NEAR(q.y, std::sin(theta / 2), 1e-12);
    EXPECT_NEAR(q.z, 0.0, 1e-12);
    EXPECT_NEAR(q.w, 0.0, 1e-12);
    EXPECT_NEAR(grasp_angle_of(grasp_rotation(theta)), theta, 1e-12);
    // The gripper's z axis points down.
    EXPECT_NEAR(grasp_rotation(theta)(2, 2), -1.0, 1e-12);
  }
}

TEST(Orientation, RoundTripsRandomRotations) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), half(-1.5, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const Rpy rpy{angle(rng), half(rng), angle(rng)};
    const Eigen::Matrix3d r = rpy_to_rotation(rpy);
    const Rpy back = rotation_to_rpy(r);
    EXPECT_NEAR(back.roll, rpy.roll, 1e-9);
    EXPECT_NEAR(back.pitch, rpy.pitch, 1e-9);
    EXPECT_NEAR(back.yaw, rpy.yaw, 1e-9);
    const Quaternion q = rpy_to_quaternion(rpy);
    EXPECT_GE(q.w, 0.0);
    const Rpy from_q = quaternion_to_rpy(q);
    EXPECT_NEAR(from_q.roll, rpy.roll, 1e-9);
    EXPECT_NEAR(from_q.yaw, rpy.yaw, 1e-9);
    EXPECT_LT((quaternion_to_rotation(q) - r).norm(), 1e-12);
    const Pose pose{Eigen::Vector3d(0.1, -0.2, 0.3), r};
    EXPECT_LT((from_vector7(to_vector7(pose)).rotation - r).norm(), 1e-12);
  }
}

TEST(Orientation, CanonicalSignAndNormalisation) {
  const Quaternion q = canonical(Quaternion{0.0, 0.0, -2.0, -2.0});
  EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-12);
  const Quaternion tie = canonical(Quaternion{-0.6, 0.8, 0.0, 0.0});
  EXPECT_NEAR(tie.x, 0.6, 1e-12);
  EXPECT_THROW(canonical(Quaternion{0, 0, 0, 0}), ValueError);
}

TEST(Orientation, GimbalLockFollowsTf) {
  const Rpy rpy = rotation_to_rpy(rpy_to_rotation(Rpy{0.4, kPi / 2, 0.0}));
  EXPECT_NEAR(rpy.pitch, kPi / 2, 1e-9);
  EXPECT_NEAR(rpy.yaw, 0.0, 1e-12);
  EXPECT_LT((rpy_to_rotation(rpy) - rpy_to_rotation(Rpy{0.4, kPi / 2, 0.0})).norm(), 1e-9);
}

TEST(Orientation, FoldsGraspAnglesByHalfTurns) {
  EXPECT_NEAR(fold_grasp_angle(kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(fold_grasp_angle(-kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(fold_grasp_angle(3.0), 3.0 - kPi, 1e-12);
  EXPECT_NEAR(fold_grasp_angle(-2.0 + 4 * kPi), -2.0 + kPi, 1e-12);
  EXPECT_LT((grasp_rotation(0.3) - grasp_rotation(0.3 + kPi)).norm(), 1e-12);
}

TEST(Orientation, GraspErrorIgnoresTheHalfTurn) {
  const Eigen::Matrix3d a = rpy_to_rotation(Rpy{kPi, 0.0, 0.2});
  const Eigen::Matrix3d b = rpy_to_rotation(Rpy{kPi, 0.0, 0.2 + kPi + 0.01});
  EXPECT_NEAR(grasp_orientation_error(a, b), 0.01, 1e-9);
  EXPECT_NEAR(rotation_angle_between(a, b), kPi - 0.01, 1e-9);
}

}  // namespace
}  // namespace vqgrasp::kinematics
