// The safe grasp plan: phases in order, the safe height kept while travelling, the descent to
// sd below the object's top, joint limits and the maximum joint step between samples.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/kinematics/grasp_target.hpp"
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

  // The gripper closes at the bottom and stays closed; the grasp pose is reached in xy and yaw.
  for (const Waypoint& w : plan.waypoints) {
    if (w.phase == "close") {
      EXPECT_TRUE(w.gripper_closed);
      EXPECT_LT((w.pose.position.head<2>() - kGrasp.position.head<2>()).norm(), 1e-4);
      EXPECT_LT(grasp_orientation_error(w.pose.rotation, kGrasp.rotation), 1e-3);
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
  // A grasp whose angle is the travel yaw: the turn segment has length 0.
  double travel_yaw = 0.0;
  for (const Waypoint& w : first.waypoints) {
    if (w.phase == "above") travel_yaw = grasp_angle_of(w.pose.rotation);
  }
  const Pose aligned{kGrasp.position, grasp_rotation(travel_yaw)};
  const GraspPlan plan = plan_grasp(model, aligned, kObjectHeight);
  // Samples are ceil(duration * rate) per segment: never closer than half a sample period.
  const double period = 1.0 / PlanOptions().rate_hz;
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    EXPECT_GE(plan.waypoints[i].time_s - plan.waypoints[i - 1].time_s, 0.5 * period - 1e-12)
        << plan.waypoints[i].phase;
  }
}

TEST(Trajectory, RejectsImpossibleRequests) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  EXPECT_THROW(plan_grasp(model, kGrasp, 0.0), ValueError);
  PlanOptions below;
  below.table_z = -0.10;  // above the grasp point
  EXPECT_THROW(plan_grasp(model, kGrasp, kObjectHeight, below), ValueError);
  const Pose far{Eigen::Vector3d(1.8, 0.9, -0.1), grasp_rotation(0.0)};
  try {
    plan_grasp(model, far, kObjectHeight);
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("no IK solution"), std::string::npos) << e.what();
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
  const CropOffset crop = centre_crop(camera, 300, 300);
  const Eigen::Vector2d pixel = camera_to_pixel(camera, in_camera, crop);
  PixelGrasp grasp{pixel.x(), pixel.y(), 0.3, 40.0, in_camera.z(), crop};
  const RobotGrasp target = robot_grasp(camera, mapping, grasp);
  EXPECT_LT((target.pose.position - robot_point).norm(), 1e-9);
  EXPECT_NEAR(target.opening_m, 40.0 * in_camera.z() / camera.fx, 1e-12);
  EXPECT_NEAR(fold_grasp_angle(grasp_angle_of(target.pose.rotation) - 0.3 - scene.yaw_offset()),
              0.0, 1e-9);
}

}  // namespace
}  // namespace vqgrasp::kinematics
