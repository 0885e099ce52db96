// IK round trips on random reachable poses (FK of random joints within limits), the preference
// for the seed, and a clear failure for a pose out of reach.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "vqgrasp/kinematics/ik.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {
namespace {

JointVector random_joints(const ArmModel& model, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < 7; ++i)
    q(i) = std::uniform_real_distribution<double>(model.lower()(i), model.upper()(i))(rng);
  return q;
}

void round_trips(Arm arm, const std::string& frame_suffix, int count, std::uint64_t seed) {
  const ArmModel model = ArmModel::load(arm);
  const std::string frame = std::string(arm_name(arm)) + frame_suffix;
  std::mt19937_64 rng(seed);
  int failures = 0;
  double worst_position = 0.0, worst_angle = 0.0;
  for (int trial = 0; trial < count; ++trial) {
    const Pose target = model.forward(random_joints(model, rng), frame);
    const IkResult r = solve_ik(model, target, frame);
    const Pose reached = model.forward(r.joints, frame);
    const double position = (reached.position - target.position).norm();
    const double angle = rotation_angle_between(reached.rotation, target.rotation);
    worst_position = std::max(worst_position, position);
    worst_angle = std::max(worst_angle, angle);
    EXPECT_TRUE(model.within_limits(r.joints)) << "trial " << trial;
    if (!r.success || position > 1e-3 || angle > deg_to_rad(0.1)) {
      ++failures;
      ADD_FAILURE() << "trial " << trial << ": success " << r.success << ", " << position << " m, "
                    << rad_to_deg(angle) << " deg after " << r.attempts << " seeds";
    }
    EXPECT_NEAR(r.position_error_m, position, 1e-9);
  }
  EXPECT_EQ(failures, 0);
  ::testing::Test::RecordProperty("worst_position_m", std::to_string(worst_position));
  std::cout << arm_name(arm) << frame_suffix << ": worst " << worst_position << " m, "
            << rad_to_deg(worst_angle) << " deg\n";
  ::testing::Test::RecordProperty("worst_angle_deg", std::to_string(rad_to_deg(worst_angle)));
}

TEST(Ik, ThousandRandomLeftGripperPosesRoundTrip) {
  round_trips(Arm::kLeft, "_gripper", 1000, 11);
}

TEST(Ik, RandomRightFingertipPosesRoundTrip) {
  round_trips(Arm::kRight, "_fingertip", 200, 12);
}

TEST(Ik, StaysAtTheSeedWhenTheSeedSolvesIt) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = random_joints(model, rng);
    const IkResult r = solve_ik(model, model.forward(q, "left_hand"), "left_hand", q);
    EXPECT_TRUE(r.success);
    EXPECT_EQ(r.attempts, 1);
    EXPECT_LT((r.joints - q).norm(), 1e-9);
  }
}

TEST(Ik, NearbySeedGivesANearbySolution) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  JointVector q;
  q << -0.3, -0.2, 0.4, 1.2, -0.6, 1.0, 0.5;
  JointVector seed = q;
  seed.array() += 0.05;
  const IkResult r = solve_ik(model, model.forward(q, "left_gripper"), "left_gripper", seed);
  ASSERT_TRUE(r.success);
  EXPECT_LT((r.joints - q).cwiseAbs().maxCoeff(), 0.2);
}

TEST(Ik, UnreachablePoseFailsClearly) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  Pose far;
  far.position = Eigen::Vector3d(2.5, 0.5, 0.0);  // beyond the arm's ~1.3 m reach
  const IkResult r = solve_ik(model, far, "left_gripper");
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.position_error_m, 0.5);
  EXPECT_TRUE(model.within_limits(r.joints));
  try {
    solve_ik_or_throw(model, far, "left_gripper");
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no IK solution"), std::string::npos) << message;
    EXPECT_NE(message.find("2.5000"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace vqgrasp::kinematics
