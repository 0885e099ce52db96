// Runs the built baxter_kinematics and calibrate_mapping programs: exit codes, one JSON object
// on stdout, one line on stderr for errors, negative numbers on the command line, and results
// that agree with the library.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/tool_run.hpp"
#include "vqgrasp/kinematics/baxter_model.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"

namespace vqgrasp::kinematics {
namespace {

using vqgrasp::testing::ToolRun;

ToolRun run(const std::string& program, const std::string& arguments) {
  return vqgrasp::testing::run_command(program + " " + arguments);
}

ToolRun baxter(const std::string& arguments) {
  return run(BAXTER_KINEMATICS_EXE, arguments);
}
ToolRun calibrate(const std::string& arguments) {
  return run(CALIBRATE_MAPPING_EXE, arguments);
}

int lines(const std::string& text) {
  int count = 0;
  for (char c : text) count += c == '\n';
  return count;
}

nlohmann::json parse_one_object(const ToolRun& r) {
  EXPECT_EQ(lines(r.out), 1) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.is_object());
  return j;
}

TEST(BaxterKinematicsTool, FkJsonMatchesTheLibraryWithNegativeJoints) {
  const ToolRun r = baxter("fk --arm left --joints -0.5,-0.55,0.1,0.75,-0.2,1.26,-1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = parse_one_object(r);
  const ArmModel model = ArmModel::load(Arm::kLeft);
  JointVector q;
  q << -0.5, -0.55, 0.1, 0.75, -0.2, 1.26, -1;
  const Pose expected = model.forward(q, "left_gripper");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["position"][i].get<double>(), expected.position(i), 1e-9);
  }
  const Quaternion e = expected.quaternion();
  EXPECT_GE(j["orientation"][3].get<double>(), 0.0);
  EXPECT_NEAR(j["orientation"][0].get<double>(), e.x, 1e-9);
  EXPECT_NEAR(j["orientation"][3].get<double>(), e.w, 1e-9);
}

TEST(BaxterKinematicsTool, FkTextAndFrames) {
  const ToolRun r =
      baxter("fk --arm right --joints=0,-0.55,0,0.75,0,1.26,0 --frame right_fingertip");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("right_fingertip"), std::string::npos);
  EXPECT_NE(r.out.find("position"), std::string::npos);
}

TEST(BaxterKinematicsTool, IkRoundTripsAnFkPose) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  JointVector q;
  q << 0.2, -0.3, -0.4, 1.1, 0.3, 0.8, -0.6;
  const Pose pose = model.forward(q, "left_hand");
  const Quaternion o = pose.quaternion();
  std::ostringstream args;
  args.precision(12);
  args << "ik --arm left --frame left_hand --json --position " << pose.position.x() << ","
       << pose.position.y() << "," << pose.position.z() << " --quaternion " << o.x << "," << o.y
       << "," << o.z << "," << o.w << " --seed -0.1,-0.3,-0.4,1.0,0.3,0.8,-0.6";
  const ToolRun r = baxter(args.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = parse_one_object(r);
  EXPECT_LT(j["position_error_m"].get<double>(), 1e-3);
  EXPECT_LT(j["orientation_error_deg"].get<double>(), 0.1);
  const std::vector<double> joints = j["joints"];
  ASSERT_EQ(joints.size(), 7u);
  const Pose reached = model.forward(Eigen::Map<const JointVector>(joints.data()), "left_hand");
  EXPECT_LT((reached.position - pose.position).norm(), 1e-3);
}

TEST(BaxterKinematicsTool, UnreachableIkFailsWithOneLine) {
  const ToolRun r = baxter("ik --arm left --position 2.5,0.2,0.1 --quaternion 1,0,0,0 --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no IK solution"), std::string::npos) << r.err;
}

TEST(BaxterKinematicsTool, UsageErrorsExitTwo) {
  EXPECT_EQ(baxter("fk --joints 1,2,3").status, 2);
  EXPECT_EQ(baxter("fk --arm middle --joints 0,0,0,0,0,0,0").status, 2);
  EXPECT_EQ(baxter("ik --position 1,x,3 --quaternion 0,0,0,1").status, 2);
  EXPECT_EQ(baxter("ik --position 0.7,0.2,0 --quaternion 0,0,0,0").status, 2);
  EXPECT_EQ(baxter("").status, 2);
  EXPECT_EQ(baxter("--help").status, 0);
  const ToolRun version = baxter("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find("baxter_kinematics"), std::string::npos);
}

class CalibratedTools : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = vqgrasp::testing::process_scratch_folder().string() + "/";
    ASSERT_EQ(calibrate("synthesize --output " + dir_ + "fit.csv --seed 1").status, 0);
    ASSERT_EQ(calibrate("synthesize --output " + dir_ + "check.csv --seed 2 --positions 20").status,
              0);
  }
  std::string dir_;
};

TEST_F(CalibratedTools, FitReportsRankAndResiduals) {
  const ToolRun r = calibrate("fit --observations " + dir_ + "fit.csv --check " + dir_ +
                              "check.csv --output " + dir_ + "tm.yaml --rigid-output " + dir_ +
                              "rigid.yaml --residuals " + dir_ + "residuals.csv --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = parse_one_object(r);
  EXPECT_EQ(j["rank"].get<int>(), 42);
  EXPECT_EQ(j["unknowns"].get<int>(), 56);
  ASSERT_EQ(j["undetermined"].size(), 2u);
  EXPECT_LT(j["dense_check_max_difference"].get<double>(), 1e-8);
  const double noise = SyntheticScene().position_noise_m * std::sqrt(3.0);
  EXPECT_LT(j["rms"]["check"]["affine"]["position_m"].get<double>(), 2 * noise);
  EXPECT_LT(j["rms"]["check"]["rigid"]["position_m"].get<double>(), 2 * noise);
  std::ifstream table(dir_ + "residuals.csv");
  std::string header;
  std::getline(table, header);
  EXPECT_EQ(header.rfind("set,index,affine_position_mm", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(table, line);) ++rows;
  EXPECT_EQ(rows, 40 + 80);
}

TEST_F(CalibratedTools, PlanKeepsTheSafeHeight) {
  ASSERT_EQ(calibrate("fit --observations " + dir_ + "fit.csv --output " + dir_ + "tm.yaml").status,
            0);
  const SyntheticScene scene;
  const CameraModel camera = load_camera(default_camera_file());
  const Eigen::Vector3d target(0.68, 0.22, -0.15);
  const Eigen::Vector3d in_camera =
      scene.camera_rotation.transpose() * (target - scene.camera_position);
  const Eigen::Vector2d pixel = camera_to_pixel(camera, in_camera);
  std::ostringstream args;
  args << "plan --arm left --pixel " << pixel.x() << "," << pixel.y() << " --angle -0.4"
       << " --opening 40 --depth " << in_camera.z() << " --object-height 0.05 --mapping " << dir_
       << "tm.yaml --safe-height 0.20 --json";
  const ToolRun r = baxter(args.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = parse_one_object(r);
  const double safe_z = j["safe_z"].get<double>();
  EXPECT_NEAR(safe_z, j["table_z"].get<double>() + 0.20, 1e-9);
  EXPECT_NEAR(j["grasp"]["position"][0].get<double>(), target.x(), 0.01);
  bool closed = false;
  for (const auto& w : j["waypoints"]) {
    const std::string phase = w["phase"];
    if (phase == "above" || phase == "turn" || phase == "return") {
      EXPECT_GE(w["position"][2].get<double>(), safe_z - 1e-4) << phase;
    }
    closed = closed || w["gripper"] == "closed";
  }
  EXPECT_TRUE(closed);
}

TEST_F(CalibratedTools, PlanPixelsAreThoseOfTheWholeImage) {
  ASSERT_EQ(calibrate("fit --observations " + dir_ + "fit.csv --output " + dir_ + "tm.yaml").status,
            0);
  const std::string common =
      " --angle 0.2 --opening 30 --depth 0.72 --object-height 0.05 --json --mapping " + dir_ +
      "tm.yaml";
  const ToolRun full = baxter("plan --pixel 330,250" + common);
  ASSERT_EQ(full.status, 0) << full.err;
  // The grasp is where the camera sees that pixel of the whole image (no crop offset to add).
  const SyntheticScene scene;
  const CameraModel camera = load_camera(default_camera_file());
  const Eigen::Vector3d expected =
      scene.camera_rotation * pixel_to_camera(camera, 330, 250, 0.72) + scene.camera_position;
  const nlohmann::json a = parse_one_object(full);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a["grasp"]["position"][i].get<double>(), expected(i), 0.01);
  }
  // The detector maps its grasps back to the image: a second crop model is refused.
  EXPECT_EQ(baxter("plan --pixel 160,160 --crop 170,90" + common).status, 2);
}

TEST_F(CalibratedTools, MalformedCsvNamesFileAndLine) {
  const std::string bad = dir_ + "bad.csv";
  std::ofstream(bad) << "cx,cy,cz,cqx,cqy,cqz,cqw,rx,ry,rz,rqx,rqy,rqz,rqw\n"
                        "1,2,3,1,0,0,0,1,2,3,1,0,0,0\n1,2,three,1,0,0,0,1,2,3,1,0,0,0\n";
  const ToolRun r = calibrate("fit --observations " + bad + " --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.csv:3:"), std::string::npos) << r.err;
}

TEST_F(CalibratedTools, MalformedMappingYamlIsNamed) {
  const std::string bad = dir_ + "bad_mapping.yaml";
  std::ofstream(bad) << "%YAML:1.0\n---\nkind: affine\nT_m: [ 1, 2\n";
  const ToolRun r = baxter(
      "plan --pixel 1,2 --angle 0 --opening 1 --depth 0.7 --object-height 0.05 "
      "--mapping " +
      bad);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad_mapping.yaml"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vqgrasp::kinematics
