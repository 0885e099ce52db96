// The simulated check of the chain on a few scenes: with the ground-truth maps and a mapping
// calibrated from simulated observations the goal is met in every scene; the paper's 7x7 mapping
// misses it; a detector that finds nothing fails every scene, each one reported.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/robot/chain_check.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::robot {
namespace {

ChainCheckOptions few(int scenes, const std::string& mapping) {
  ChainCheckOptions o;
  o.scenes = scenes;
  o.mapping = mapping;
  return o;
}

TEST(ChainCheck, MeetsTheGoalWithTheRigidMapping) {
  const ChainReport r = run_chain_check(few(8, "rigid"));
  ASSERT_EQ(r.scenes.size(), 8u);
  EXPECT_EQ(r.planned, 8);
  for (const SceneOutcome& s : r.scenes) {
    EXPECT_EQ(s.status, PlanStatus::kPlanned) << s.index << ": " << s.reason;
    EXPECT_TRUE(s.within_limits) << s.index;
    EXPECT_TRUE(s.above_table) << s.index;
    EXPECT_GE(s.lowest_fingertip_z, -0.20) << s.index;
    EXPECT_LT(s.position_error_mm, 20.0) << s.index;
    EXPECT_LT(s.yaw_error_deg, 5.0) << s.index;
    EXPECT_GT(s.waypoints, 20) << s.index;
    EXPECT_GE(s.matched, 0);
    EXPECT_LT(s.matched, s.objects);
  }
  EXPECT_LE(r.position_mm.median, 10.0);
  EXPECT_LE(r.yaw_deg.median, 10.0);
  EXPECT_LE(r.position_mm.median, r.position_mm.p90);
  EXPECT_LE(r.position_mm.p90, r.position_mm.max);
  // The calibration's own residual is about the observation noise (3.5 mm RMS in 3-D).
  EXPECT_GT(r.calibration_rms_position_mm, 2.0);
  EXPECT_LT(r.calibration_rms_position_mm, 6.0);
  EXPECT_TRUE(r.goal_met);

  const nlohmann::json j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["scenes"], 8);
  EXPECT_EQ(j["detector"], "ground_truth_maps");
  EXPECT_EQ(j["summary"]["planned"], 8);
  EXPECT_EQ(j["summary"]["goal_met"], true);
  EXPECT_DOUBLE_EQ(j["summary"]["position_error_mm"]["median"].get<double>(), r.position_mm.median);
  ASSERT_EQ(j["per_scene"].size(), 8u);
  EXPECT_DOUBLE_EQ(j["per_scene"][3]["yaw_error_deg"].get<double>(), r.scenes[3].yaw_error_deg);
  EXPECT_NEAR(j["camera"]["position"][2].get<double>(), 0.60, 1e-12);

  std::istringstream csv(scenes_csv(r));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("scene,objects,status,position_error_mm,yaw_error_deg", 0), 0u) << line;
  int rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(line.find(std::to_string(rows) + ",", 0), 0u) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 8);
  const std::string text = to_text(r);
  EXPECT_NE(text.find("goal"), std::string::npos);
  EXPECT_NE(text.find(" met"), std::string::npos);
}

TEST(ChainCheck, ThePapersLinearMappingMissesTheGoal) {
  const ChainReport r = run_chain_check(few(4, "linear7x7"));
  EXPECT_GT(r.position_mm.median, 10.0);
  EXPECT_FALSE(r.goal_met);
  EXPECT_NE(to_text(r).find("NOT met"), std::string::npos);
}

TEST(ChainCheck, EveryFailedSceneIsReported) {
  const ChainReport r = run_chain_check(
      few(3, "affine"), [](const TabletopScene&) { return detect::Detection{}; }, "nothing");
  ASSERT_EQ(r.scenes.size(), 3u);
  EXPECT_EQ(r.planned, 0);
  EXPECT_FALSE(r.goal_met);
  for (const SceneOutcome& s : r.scenes) {
    EXPECT_EQ(s.status, PlanStatus::kNoGrasp);
    EXPECT_FALSE(s.reason.empty());
  }
  const std::string text = to_text(r);
  EXPECT_NE(text.find("no_grasp"), std::string::npos) << text;
  EXPECT_NE(text.find("planned 0 of 3"), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["per_scene"][2]["status"], "no_grasp");
  EXPECT_EQ(j["detector"], "nothing");
}

TEST(ChainCheck, RejectsAnUnknownMapping) {
  try {
    run_chain_check(few(1, "quadratic"));
    FAIL() << "expected a ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid"), std::string::npos) << e.what();
  }
  EXPECT_THROW(run_chain_check(few(0, "rigid")), ValueError);
}

}  // namespace
}  // namespace vqgrasp::robot
