// plan_grasp and simulate_grasp_chain run as programs. plan_grasp on real Cornell images with the
// shipped camera and a mapping from calibrate_mapping (the synthetic rig's camera pose: 0.8 m
// above the table, looking down) plans the grasp predict_grasp detects, for the PyTorch-made
// GGCNN2 fixture and for a GGCNN2 that train_rggcnn2 trains for a few seconds in the test; its
// CSV, overlay and errors; the simulated check on a few scenes; the docs' example program.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "detect/tool_runner.hpp"
#include "robot/rig_mapping.hpp"
#include "vqgrasp/grasp/overlay.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::cornell_dir;
using testing::quoted;
using testing::run_tool;

const fs::path kCheckpoint = fs::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";

class RobotTools : public testing::CornellToolTest {
 protected:
  void SetUp() override {
    CornellToolTest::SetUp();
    if (IsSkipped()) return;
    ASSERT_TRUE(testing::fit_synthetic_rig_mapping(dir_, mapping()));
  }
  fs::path mapping() const { return dir_ / "rigid.yaml"; }
  // plan_grasp with the shipped camera and the fitted mapping.
  testing::ToolRun plan(const fs::path& checkpoint, const fs::path& image,
                        const std::string& more) const {
    return run_tool("plan_grasp", "--checkpoint " + quoted(checkpoint) + " --image " +
                                      quoted(image) + " --mapping " + quoted(mapping()) +
                                      " --arm left " + more);
  }
  // predict_grasp's best grasp and plan_grasp's grasp, field by field.
  void expect_same_grasp(const fs::path& checkpoint, const fs::path& image,
                         const std::string& more) const {
    const testing::ToolRun predicted = run_tool(
        "predict_grasp", quoted(image) + " --checkpoint " + quoted(checkpoint) + " --json");
    ASSERT_EQ(predicted.status, 0) << predicted.err;
    const Json grasps = Json::parse(predicted.out)["grasps"];
    const testing::ToolRun planned = plan(checkpoint, image, more + " --json");
    ASSERT_FALSE(planned.out.empty()) << planned.err;
    const Json j = Json::parse(planned.out);
    if (grasps.empty()) {
      EXPECT_EQ(j["status"], "no_grasp") << image;
      EXPECT_EQ(planned.status, 1);
      return;
    }
    EXPECT_EQ(j["grasp"], grasps[0]) << image;
    EXPECT_EQ(planned.status, j["status"] == "planned" ? 0 : 1) << planned.err;
  }
};

TEST_F(RobotTools, PlanGraspPlansTheGraspPredictGraspDetects) {
  for (const char* id : {"0101", "0150"}) {
    expect_same_grasp(kCheckpoint, cornell_dir() / ("pcd" + std::string(id) + "r.png"),
                      "--table-distance 0.8 --object-height 0.05");
  }
  const fs::path image = cornell_dir() / "pcd0100r.png";
  const testing::ToolRun r =
      plan(kCheckpoint, image,
           "--table-distance 0.8 --object-height 0.05 --json --csv " + quoted(dir_ / "w.csv") +
               " --overlay " + quoted(dir_ / "o.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["status"], "planned") << j["reason"];
  EXPECT_EQ(j["depth_pixels"], 0);
  EXPECT_NEAR(j["object_height_m"].get<double>(), 0.05, 1e-9);
  const Json& waypoints = j["plan"]["waypoints"];
  ASSERT_GT(waypoints.size(), 10u);
  // The CSV holds the same waypoints with their time stamps.
  std::ifstream csv(dir_ / "w.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("time_s,phase,gripper,left_s0,", 0), 0u) << line;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    std::istringstream fields(line);
    std::string time, phase;
    std::getline(fields, time, ',');
    std::getline(fields, phase, ',');
    EXPECT_NEAR(std::stod(time), waypoints[rows]["time_s"].get<double>(), 1e-3);
    EXPECT_EQ(phase, waypoints[rows]["phase"]);
    ++rows;
  }
  EXPECT_EQ(rows, waypoints.size());
  // The overlay draws the chosen grasp in red beside the maps.
  const cv::Mat overlay = cv::imread((dir_ / "o.png").string());
  EXPECT_EQ(overlay.size(), cv::Size(640 + 3 * 480, 480 + vqgrasp::grasp::kColourBarHeight));
  const cv::Point2d a(j["grasp"]["corners"][1][0].get<double>(),
                      j["grasp"]["corners"][1][1].get<double>());
  const cv::Point2d b(j["grasp"]["corners"][2][0].get<double>(),
                      j["grasp"]["corners"][2][1].get<double>());
  const cv::Vec3b px = overlay.at<cv::Vec3b>(cvRound((a.y + b.y) / 2), cvRound((a.x + b.x) / 2));
  EXPECT_GT(px[2], 180);
  EXPECT_LT(px[1], 100);
  // The text form says the same.
  const testing::ToolRun text =
      plan(kCheckpoint, image, "--table-distance 0.8 --object-height 0.05");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out.rfind("image grasp 1: centre (", 0), 0u) << text.out;
  EXPECT_NE(text.out.find("the table distance"), std::string::npos) << text.out;
}

TEST_F(RobotTools, PlanGraspReadsTheDepthImage) {
  const fs::path image = cornell_dir() / "pcd0100r.png";
  const testing::ToolRun r =
      plan(kCheckpoint, image, "--depth " + quoted(cornell_dir() / "pcd0100d.tiff") + " --json");
  ASSERT_FALSE(r.out.empty()) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_GT(j["depth_pixels"].get<int>(), 10) << r.out;
  EXPECT_GT(j["depth_m"].get<double>(), 0.3) << r.out;
  EXPECT_LT(j["depth_m"].get<double>(), 1.5) << r.out;
  expect_same_grasp(kCheckpoint, image, "--depth " + quoted(cornell_dir() / "pcd0100d.tiff"));
}

TEST_F(RobotTools, PlanGraspWithACheckpointTrainedInTheTest) {
  ASSERT_EQ(
      run_tool("make_synthetic_cornell", "--out " + quoted(dir_ / "data") + " --count 6 --seed 2")
          .status,
      0);
  const testing::ToolRun trained = run_tool(
      "train_rggcnn2", "--data " + quoted(dir_ / "data") +
                           " --model ggcnn2 --split all --epochs 2 --batch 3 --crop 240 --size 64 "
                           "--val-share 0 --threads 1 --json --out " +
                           quoted(dir_ / "run"));
  ASSERT_EQ(trained.status, 0) << trained.err;
  const fs::path checkpoint = dir_ / "run" / "last.safetensors";
  ASSERT_TRUE(fs::exists(checkpoint));
  for (const char* id : {"0100", "0132"}) {
    expect_same_grasp(checkpoint, cornell_dir() / ("pcd" + std::string(id) + "r.png"),
                      "--table-distance 0.8 --object-height 0.05");
  }
}

TEST_F(RobotTools, PlanGraspErrors) {
  const std::string image = " --image " + quoted(cornell_dir() / "pcd0100r.png");
  const std::string checkpoint = " --checkpoint " + quoted(kCheckpoint);
  EXPECT_EQ(run_tool("plan_grasp", checkpoint + image).status, 2);  // no mapping
  // A table distance goes with an object height, and neither with a depth image.
  EXPECT_EQ(plan(kCheckpoint, cornell_dir() / "pcd0100r.png", "--table-distance 0.8").status, 2);
  EXPECT_EQ(plan(kCheckpoint, cornell_dir() / "pcd0100r.png",
                 "--depth " + quoted(cornell_dir() / "pcd0100d.tiff") +
                     " --table-distance 0.8 --object-height 0.05")
                .status,
            2);
  // No depth and no table distance: a reason, exit 1.
  const testing::ToolRun missing = plan(kCheckpoint, cornell_dir() / "pcd0100r.png", "--json");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(Json::parse(missing.out)["status"], "depth_missing");
  EXPECT_NE(missing.err.find("not planned (depth_missing)"), std::string::npos) << missing.err;
  // A mapping file that is not one names the file.
  const testing::ToolRun bad = run_tool(
      "plan_grasp", checkpoint + image + " --mapping " + quoted(cornell_dir() / "pcd0100cpos.txt"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("pcd0100cpos.txt"), std::string::npos) << bad.err;
  // An image of another size than the camera's is refused, naming both sizes.
  cv::Mat small;
  cv::resize(cv::imread((cornell_dir() / "pcd0100r.png").string()), small, cv::Size(320, 240));
  cv::imwrite((dir_ / "small.png").string(), small);
  const testing::ToolRun sized =
      plan(kCheckpoint, dir_ / "small.png", "--table-distance 0.8 --object-height 0.05");
  EXPECT_EQ(sized.status, 1);
  EXPECT_NE(sized.err.find("320x240"), std::string::npos) << sized.err;
}

TEST_F(RobotTools, SimulatedChainOnAFewScenes) {
  const testing::ToolRun r =
      run_tool("simulate_grasp_chain", "--scenes 3 --json --csv " + quoted(dir_ / "scenes.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["summary"]["planned"], 3);
  EXPECT_EQ(j["summary"]["goal_met"], true);
  EXPECT_LE(j["summary"]["position_error_mm"]["median"].get<double>(), 10.0);
  std::ifstream csv(dir_ / "scenes.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 4);
  const testing::ToolRun linear =
      run_tool("simulate_grasp_chain", "--scenes 2 --mapping linear7x7");
  EXPECT_EQ(linear.status, 1);
  EXPECT_NE(linear.out.find("NOT met"), std::string::npos) << linear.out;
  EXPECT_NE(linear.err.find("goal is not met"), std::string::npos) << linear.err;
  EXPECT_EQ(run_tool("simulate_grasp_chain", "--mapping cubic").status, 2);
}

TEST_F(RobotTools, DocumentationExampleRuns) {
  const testing::ToolRun r = testing::run_command(
      std::string(VQG_BINARY_DIR) + "/examples/example_plan_grasp " + quoted(kCheckpoint) + " " +
      quoted(cornell_dir() / "pcd0100r.png") + " " + quoted(mapping()));
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find(" s home "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" s close "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace vqgrasp
