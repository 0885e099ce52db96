// The safe grasp plan: phases in order, the safe height kept while travelling, the descent to
// sd below the object's top, joint limits and the maximum joint step between samples.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/kinematics/grasp_target.hpp"
#include "vqgrasp/kinematics/gripper.hpp"
#include "vqgrasp/kinematics/plan_error.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"
#include "vqgrasp/kinematics/trajectory.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {

const Pose kGrasp{Eigen::Vector3d(0.70, 0.25, -0.14), grasp_rotation(0.4)};
constexpr double kObjectHeight = 0.06;

TEST(Trajectory, KeepsTheSafeHeightAndDescendsToTheGrasp) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  PlanOptions options;
  const GraspPlan plan = plan_grasp(model, kGrasp, kObjectHeight, options);
  EXPECT_NEAR(plan.table_z, -0.20, 1e-12);
  EXPECT_NEAR(plan.safe_z, 0.0, 1e-12);
  EXPECT_NEAR(plan.grasp_z, -0.14 - 0.2 * kObjectHeight, 1e-12);

  const std::vector<std::string> order{"home",  "above", "turn",  "descend",
                                       "close", "lift",  "return"};
  std::vector<std::string> phases;
  for (const Waypoint& w : plan.waypoints)
    if (phases.empty() || phases.back() != w.phase) phases.push_back(w.phase);
  EXPECT_EQ(phases, order);

  double lowest = 1e9, previous_time = -1.0;
  const Waypoint* last = nullptr;
  for (const Waypoint& w : plan.waypoints) {
    EXPECT_TRUE(model.within_limits(w.joints)) << w.phase;
    EXPECT_GT(w.time_s, previous_time) << w.phase;
    previous_time = w.time_s;
    if (w.phase == "above" || w.phase == "turn" || w.phase == "return") {
      EXPECT_GE(w.pose.position.z(), plan.safe_z - 1e-4) << w.phase << " at " << w.time_s;
    }
    if (last != nullptr) {
      EXPECT_LE((w.joints - last->joints).cwiseAbs().maxCoeff(), options.max_joint_step_rad);
    }
    EXPECT_GE(w.pose.position.z(), plan.table_z);
    lowest = std::min(lowest, w.pose.position.z());
    last = &w;
  }
  EXPECT_NEAR(lowest, plan.grasp_z, 1e-4);

  // The gripper closes at the bottom and stays closed; the grasp pose is reached in xy, pointing
  // down, with the jaws (the tool's y axis) closing along the grasp's x axis.
  for (const Waypoint& w : plan.waypoints) {
    if (w.phase == "close") {
      EXPECT_TRUE(w.gripper_closed);
      EXPECT_LT((w.pose.position.head<2>() - kGrasp.position.head<2>()).norm(), 1e-4);
      EXPECT_NEAR(fold_grasp_angle(closing_yaw(w.pose.rotation) - 0.4), 0.0, 1e-3);
      EXPECT_GT(w.pose.rotation.col(2).dot(Eigen::Vector3d(0, 0, -1)), 1 - 1e-6);
      EXPECT_NEAR(std::abs(w.pose.rotation.col(1).dot(kGrasp.rotation.col(0))), 1.0, 1e-3);
    }
    if (w.phase == "lift") {
      EXPECT_TRUE(w.gripper_closed);
    }
    if (w.phase == "descend") {
      EXPECT_FALSE(w.gripper_closed);
    }
  }
  EXPECT_LT((plan.waypoints.back().joints - model.neutral()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Trajectory, HomeBelowTheSafeHeightRisesFirst) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  PlanOptions options;
  options.safe_height_m = 0.25;
  options.table_z = -0.16;
  options.frame = "left_fingertip";
  const GraspPlan plan = plan_grasp(model, kGrasp, kObjectHeight, options);
  EXPECT_NEAR(plan.safe_z, 0.09, 1e-12);
  EXPECT_EQ(plan.frame, "left_fingertip");
  const double home_z = plan.waypoints.front().pose.position.z();
  ASSERT_LT(home_z, plan.safe_z);
  EXPECT_EQ(plan.waypoints[1].phase, "raise");
  EXPECT_EQ(plan.waypoints.back().phase, "home");
  for (const Waypoint& w : plan.waypoints) {
    if (w.phase == "raise" || w.phase == "home") {  // straight up and down above home
      EXPECT_LT((w.pose.position.head<2>() - plan.waypoints.front().pose.position.head<2>()).norm(),
                1e-4);
    }
    if (w.phase == "above" || w.phase == "turn" || w.phase == "return") {
      EXPECT_GE(w.pose.position.z(), plan.safe_z - 1e-4) << w.phase;
    }
  }
}

TEST(Trajectory, SamplesStaySpacedWhenThereIsNothingToTurn) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  const GraspPlan first = plan_grasp(model, kGrasp, kObjectHeight);
  // A grasp the travelling tool already closes across: the turn segment has length 0.
  double travel_closing = 0.0;
  for (const Waypoint& w : first.waypoints) {
    if (w.phase == "above") travel_closing = closing_yaw(w.pose.rotation);
  }
  const Pose aligned{kGrasp.position, grasp_rotation(travel_closing)};
  const GraspPlan plan = plan_grasp(model, aligned, kObjectHeight);
  // Samples are ceil(duration * rate) per segment: never closer than half a sample period.
  const double period = 1.0 / PlanOptions().rate_hz;
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    EXPECT_GE(plan.waypoints[i].time_s - plan.waypoints[i - 1].time_s, 0.5 * period - 1e-12)
        << plan.waypoints[i].phase;
  }
}

PlanFailure failure_of(const ArmModel& model, const Pose& grasp, const PlanOptions& options,
                       std::string& message) {
  try {
    plan_grasp(model, grasp, kObjectHeight, options);
  } catch (const PlanError& e) {
    message = e.what();
    return e.failure();
  }
  ADD_FAILURE() << "expected a PlanError";
  return PlanFailure::kBelowTable;
}

TEST(Trajectory, RejectsImpossibleRequestsSayingWhy) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  EXPECT_THROW(plan_grasp(model, kGrasp, 0.0), ValueError);
  std::string message;
  PlanOptions below;
  below.table_z = -0.10;  // above the grasp point
  EXPECT_EQ(failure_of(model, kGrasp, below, message), PlanFailure::kBelowTable);
  EXPECT_NE(message.find("below the table"), std::string::npos) << message;
  const Pose far{Eigen::Vector3d(1.8, 0.9, -0.1), grasp_rotation(0.0)};
  EXPECT_EQ(failure_of(model, far, {}, message), PlanFailure::kUnreachable);
  EXPECT_NE(message.find("no IK solution for phase above"), std::string::npos) << message;
  EXPECT_NE(message.find("beyond the arm's reach"), std::string::npos) << message;
  // Close to the left shoulder, on the right of the body: in reach, but not within the limits.
  const Pose behind{Eigen::Vector3d(-0.25, -0.2, -0.1), grasp_rotation(0.0)};
  EXPECT_EQ(failure_of(model, behind, {}, message), PlanFailure::kJointLimits);
  EXPECT_NE(message.find("not within the joint limits"), std::string::npos) << message;
  EXPECT_STREQ(to_string(PlanFailure::kUnreachable), "unreachable");
}

TEST(Trajectory, ReachBallHoldsEveryPose) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  const ArmModel::Reach reach = model.reach("left_fingertip");
  // The left s0 axis point: arm mount (0.0246, 0.2196, 0.1186) + 0.0557 along its 45-degree x.
  EXPECT_NEAR(reach.centre.z(), 0.118588 + 0.011038, 1e-9);
  EXPECT_NEAR(reach.centre.x(), 0.024645 + 0.055695 * std::cos(0.7854), 1e-6);
  double farthest = 0.0;
  for (int i = 0; i < 200; ++i) {
    const JointVector u = (JointVector::Random().array() + 1.0) / 2.0;
    const JointVector q = model.lower() + u.cwiseProduct(model.upper() - model.lower());
    const double d = (model.forward(q, "left_fingertip").position - reach.centre).norm();
    EXPECT_LE(d, reach.radius);
    farthest = std::max(farthest, d);
  }
  EXPECT_GT(farthest, 0.8 * reach.radius);  // a bound, but not a loose one
  EXPECT_GT(reach.radius, model.reach("left_gripper").radius + 0.13);
}

TEST(Trajectory, ClosingYawIsTheToolsYAxis) {
  // A top-down tool of yaw t closes along t - 90 degrees (folded).
  for (double t : {-2.0, -0.3, 0.0, 0.7, 2.5}) {
    const Eigen::Matrix3d tool = rpy_to_rotation(Rpy{kPi, 0.0, t});
    EXPECT_NEAR(fold_grasp_angle(closing_yaw(tool) - (t - kClosingAxisYaw)), 0.0, 1e-12) << t;
  }
}

TEST(Trajectory, PixelGraspThroughCameraAndMapping) {
  // The synthetic scene's true transform as the mapping; the pixel of a known robot point.
  const SyntheticScene scene;
  RigidMapping mapping;
  mapping.rotation = scene.camera_rotation;
  mapping.translation = scene.camera_position;
  mapping.yaw_offset = scene.yaw_offset();
  const CameraModel camera = load_camera(default_camera_file());
  const Eigen::Vector3d robot_point(0.68, 0.22, -0.15);
  const Eigen::Vector3d in_camera =
      scene.camera_rotation.transpose() * (robot_point - scene.camera_position);
  const Eigen::Vector2d pixel = camera_to_pixel(camera, in_camera);
  PixelGrasp grasp{pixel.x(), pixel.y(), 0.3, 40.0, in_camera.z()};
  const RobotGrasp target = robot_grasp(camera, mapping, grasp);
  EXPECT_LT((target.pose.position - robot_point).norm(), 1e-9);
  EXPECT_NEAR(target.opening_m, 40.0 * in_camera.z() / camera.fx, 1e-12);
  EXPECT_NEAR(fold_grasp_angle(grasp_angle_of(target.pose.rotation) - 0.3 - scene.yaw_offset()),
              0.0, 1e-9);
}

}  // namespace
}  // namespace vqgrasp::kinematics
