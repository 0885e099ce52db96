// The reports of baxter_kinematics and calibrate_mapping, built by the library: the JSON keys and
// values agree with the results they report, and the text forms have their lines.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/kinematics/arm_report.hpp"
#include "vqgrasp/kinematics/mapping_fit.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"

namespace vqgrasp::kinematics {
namespace {

int lines(const std::string& text) {
  int count = 0;
  for (char c : text) count += c == '\n';
  return count;
}

class ArmReports : public ::testing::Test {
 protected:
  ArmModel model_ = ArmModel::load(Arm::kLeft);
  JointVector joints_ = (JointVector() << 0.1, -0.4, 0.0, 0.9, 0.0, 0.6, 0.2).finished();
  std::string frame_ = model_.default_frame();
};

TEST_F(ArmReports, ForwardKinematics) {
  const Pose pose = model_.forward(joints_, frame_);
  const nlohmann::json j = nlohmann::json::parse(fk_json(model_, frame_, joints_, pose));
  EXPECT_EQ(j["arm"], "left");
  EXPECT_EQ(j["frame"], frame_);
  EXPECT_EQ(j["within_limits"], model_.within_limits(joints_));
  ASSERT_EQ(j["joints"].size(), 7u);
  EXPECT_DOUBLE_EQ(j["joints"][3].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(j["position"][2].get<double>(), pose.position.z());
  EXPECT_DOUBLE_EQ(j["orientation"][3].get<double>(), pose.quaternion().w);
  const std::string text = fk_text(frame_, pose);
  EXPECT_EQ(text.rfind("frame       " + frame_ + " in base\nposition    ", 0), 0u) << text;
  EXPECT_EQ(lines(text), 4);
}

TEST_F(ArmReports, InverseKinematicsErrorsAreMeasuredAgainstTheTarget) {
  const Pose target = model_.forward(joints_, frame_);
  const IkReport exact = ik_report(model_, target, frame_, joints_);
  EXPECT_NEAR(exact.position_error_m, 0.0, 1e-12);
  EXPECT_NEAR(exact.orientation_error_deg, 0.0, 1e-6);
  JointVector moved = joints_;
  moved(0) += 0.01;
  const IkReport off = ik_report(model_, target, frame_, moved);
  EXPECT_GT(off.position_error_m, 1e-3);
  const nlohmann::json j = nlohmann::json::parse(ik_json(model_, frame_, off));
  EXPECT_EQ(j["joint_names"].size(), 7u);
  EXPECT_DOUBLE_EQ(j["joints"][0].get<double>(), moved(0));
  EXPECT_DOUBLE_EQ(j["position_error_m"].get<double>(), off.position_error_m);
  const std::string text = ik_text(model_, off);
  EXPECT_EQ(lines(text), 8);
  EXPECT_EQ(text.rfind(model_.joint_names()[0] + " 0.110000\n", 0), 0u) << text;
}

TEST_F(ArmReports, PlanListsEveryWaypoint) {
  RobotGrasp grasp;
  grasp.pose = model_.forward(joints_, frame_);
  grasp.opening_m = 0.04;
  GraspPlan plan;
  plan.frame = frame_;
  plan.table_z = -0.2;
  plan.safe_z = 0.0;
  plan.grasp_z = -0.15;
  for (const char* phase : {"home", "above", "close"})
    plan.waypoints.push_back(
        {0.5 * plan.waypoints.size(), phase, joints_, grasp.pose, std::string(phase) == "close"});
  const nlohmann::json j = nlohmann::json::parse(plan_json(model_, "affine", grasp, plan));
  EXPECT_EQ(j["mapping"], "affine");
  EXPECT_DOUBLE_EQ(j["grasp"]["opening_m"].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(j["grasp_z"].get<double>(), -0.15);
  ASSERT_EQ(j["waypoints"].size(), 3u);
  EXPECT_EQ(j["waypoints"][1]["phase"], "above");
  EXPECT_EQ(j["waypoints"][2]["gripper"], "closed");
  EXPECT_DOUBLE_EQ(j["waypoints"][2]["time_s"].get<double>(), 1.0);
  const std::string text = plan_text(grasp, plan);
  EXPECT_EQ(lines(text), 3 + 3);
  EXPECT_NE(text.find("\n1.0000 close closed "), std::string::npos) << text;
}

TEST(MappingFitReport, ScoresEveryCandidateOnEverySet) {
  const std::vector<Observation> fit = synthesize_observations(SyntheticScene{}, 10, 1);
  const std::vector<Observation> check = synthesize_observations(SyntheticScene{}, 4, 2);
  const MappingFit result = fit_mappings(fit, check, {});
  EXPECT_LT(result.dense_check_max_difference, 1e-6);
  const nlohmann::json j = nlohmann::json::parse(to_json(result));
  EXPECT_EQ(j["observations"], fit.size());
  EXPECT_EQ(j["unknowns"], 56);
  for (const char* set : {"fit", "check"})
    for (const char* name : {"affine", "rigid", "linear7x7"}) {
      ASSERT_TRUE(j["rms"][set].contains(name)) << set << " " << name;
      EXPECT_GE(j["rms"][set][name]["position_m"].get<double>(), 0.0) << set << " " << name;
    }
  EXPECT_LT(j["rms"]["check"]["affine"]["position_m"].get<double>(), 0.01);
  EXPECT_NE(to_text(result).find("  check rigid "), std::string::npos);
  const std::string table = residual_table(result);
  EXPECT_EQ(table.rfind("set,index,affine_position_mm,affine_orientation_deg,rigid_", 0), 0u);
  EXPECT_EQ(lines(table), static_cast<int>(1 + fit.size() + check.size()));
  const nlohmann::json without_check =
      nlohmann::json::parse(to_json(fit_mappings(fit, std::nullopt, {})));
  EXPECT_FALSE(without_check["rms"].contains("check"));
}

}  // namespace
}  // namespace vqgrasp::kinematics
