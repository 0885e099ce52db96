// predict_grasp and evaluate_iou --checkpoint with a GGCNN2 whose weights come from PyTorch
// (tests/fixtures/models): predict_grasp returns the grasps evaluate_iou detects for the same
// image and window, and its overlay draws them; the docs' example program runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tool_runner.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/models/checkpoint.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;

using testing::quoted;
const fs::path kCornell = testing::cornell_dir();
const fs::path kCheckpoint = fs::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";

using CheckpointTools = testing::CornellToolTest;

}  // namespace

TEST_F(CheckpointTools, PredictGraspReturnsWhatEvaluateIouDetects) {
  // Two images (fold 0 of 10), three grasps each.
  const testing::ToolRun evaluation = testing::run_tool(
      "evaluate_iou", "--data " + quoted(kCornell) + " --checkpoint " + quoted(kCheckpoint) +
                          " --split kfold:10:0 --top-n 3 --json --out " + quoted(dir_ / "out"));
  ASSERT_EQ(evaluation.status, 0) << evaluation.err;
  const Json summary = Json::parse(evaluation.out);
  ASSERT_EQ(summary["images"].get<int>(), 2);
  EXPECT_EQ(summary["missing"].size(), 0u);
  // Overlays carry the three heat maps beside the image.
  const cv::Mat overlay = cv::imread((dir_ / "out" / "overlays" / "pcd0100.png").string());
  EXPECT_EQ(overlay.size(), cv::Size(640 + 3 * 480, 480 + vqgrasp::grasp::kColourBarHeight));

  const data::GraspDataset dataset(kCornell);
  int compared = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const data::Sample& s = dataset[i];
    const std::vector<grasp::GraspRectangle> detected =
        data::read_rectangle_file(dir_ / "out" / "predictions" / ("pcd" + s.id + "grasps.txt"))
            .rectangles;
    // evaluate_iou windows the image about the mean centre of its positive rectangles.
    const cv::Point2d centre = grasp::mean_centre(s.positives);
    const fs::path png = dir_ / ("overlay" + s.id + ".png");
    const testing::ToolRun run = testing::run_tool(
        "predict_grasp", quoted(s.files.rgb) + " --checkpoint " + quoted(kCheckpoint) +
                             " --grasps 3 --json --center " + std::to_string(centre.x) + "," +
                             std::to_string(centre.y) + " --overlay " + quoted(png));
    ASSERT_EQ(run.status, 0) << run.err;
    const Json grasps = Json::parse(run.out)["grasps"];
    ASSERT_EQ(grasps.size(), detected.size()) << s.id;
    const cv::Mat drawn = cv::imread(png.string());
    const cv::Mat original = cv::imread(s.files.rgb.string());
    for (std::size_t g = 0; g < detected.size(); ++g) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(grasps[g]["corners"][c][0].get<double>(), detected[g].corner(c).x, 2e-3);
        EXPECT_NEAR(grasps[g]["corners"][c][1].get<double>(), detected[g].corner(c).y, 2e-3);
      }
      EXPECT_DOUBLE_EQ(grasps[g]["jaw"].get<double>(), grasps[g]["opening"].get<double>() / 2);
      ++compared;
    }
    if (!detected.empty()) {
      // The best grasp is drawn in red: the middle of its first finger edge (corners 1-2).
      const cv::Point2d mid = (detected[0].corner(1) + detected[0].corner(2)) * 0.5;
      const cv::Vec3b px = drawn.at<cv::Vec3b>(cvRound(mid.y), cvRound(mid.x));
      EXPECT_GT(px[2], 180) << s.id;
      EXPECT_LT(px[1], 100) << s.id;
      EXPECT_NE(px, original.at<cv::Vec3b>(cvRound(mid.y), cvRound(mid.x)));
    }
  }
  EXPECT_GT(compared, 0) << "the fixture found no grasp at all: the comparison checked nothing";
}

TEST_F(CheckpointTools, EvaluateIouScoresTheCheckpointsHeldOutImages) {
  models::CheckpointInfo info;
  const std::shared_ptr<models::Model> model = models::load_model(kCheckpoint, &info);
  info.held_out = {"0150", "0101"};
  const fs::path checkpoint = dir_ / "held_out.safetensors";
  models::save_checkpoint(checkpoint, *model, info);
  const testing::ToolRun run =
      testing::run_tool("evaluate_iou", "--data " + quoted(kCornell) + " --checkpoint " +
                                            quoted(checkpoint) + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(run.out);
  ASSERT_EQ(j["images"].get<int>(), 2);
  EXPECT_EQ(j["per_image"][0]["id"], "pcd0150");
  EXPECT_EQ(j["per_image"][1]["id"], "pcd0101");
}

// A width calibration in the checkpoint scales every detected opening (the same grasps, so the
// opening ratios halve); --width-calibration 1 scores the raw widths; --write-calibrated stores
// the calibration that makes the median ratio 1 (only for a checkpoint).
TEST_F(CheckpointTools, EvaluateIouAppliesTheStoredWidthCalibration) {
  models::CheckpointInfo info;
  const std::shared_ptr<models::Model> model = models::load_model(kCheckpoint, &info);
  info.extra["width_calibration"] = "0.5";
  const fs::path checkpoint = dir_ / "calibrated.safetensors";
  models::save_checkpoint(checkpoint, *model, info);
  const auto median_ratio = [&](const std::string& flags, const std::string& says) {
    const testing::ToolRun run = testing::run_tool(
        "evaluate_iou", "--data " + quoted(kCornell) + " --checkpoint " + quoted(checkpoint) +
                            " --split kfold:5:0 --json" + flags);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.err.find(says), std::string::npos) << run.err;
    const Json j = Json::parse(run.out);
    EXPECT_GT(j["opening_ratio"]["images"].get<int>(), 0) << "nothing detected: nothing compared";
    return j["opening_ratio"]["median"].get<double>();
  };
  const double calibrated = median_ratio("", "x calibration 0.5");
  const double raw = median_ratio(" --width-calibration 1", "x calibration 1");
  EXPECT_NEAR(calibrated, 0.5 * raw, 1e-5 * raw);

  // --write-calibrated: a copy whose calibration brings these images' median ratio to 1.
  const fs::path written = dir_ / "written.safetensors";
  median_ratio(" --write-calibrated " + quoted(written), "width calibration");
  const double factor =
      std::stod(models::read_checkpoint_info(written).extra.at("width_calibration"));
  EXPECT_NEAR(factor, 0.5 / calibrated, 1e-9 * factor);
  const testing::ToolRun check =
      testing::run_tool("evaluate_iou", "--data " + quoted(kCornell) + " --checkpoint " +
                                            quoted(written) + " --split kfold:5:0 --json");
  ASSERT_EQ(check.status, 0) << check.err;
  EXPECT_NEAR(Json::parse(check.out)["opening_ratio"]["median"].get<double>(), 1.0, 1e-5);
  const testing::ToolRun refused = testing::run_tool(
      "evaluate_iou", "--data " + quoted(kCornell) + " --predictions " + quoted(kCornell) +
                          " --write-calibrated " + quoted(written));
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--write-calibrated needs --checkpoint"), std::string::npos)
      << refused.err;
}

TEST_F(CheckpointTools, PredictGraspTextAndErrors) {
  const std::string image = quoted(kCornell / "pcd0101r.png");
  const testing::ToolRun text =
      testing::run_tool("predict_grasp", image + " --checkpoint " + quoted(kCheckpoint));
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("1: centre ("), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(" corners ("), std::string::npos) << text.out;
  const testing::ToolRun roi =
      testing::run_tool("predict_grasp", image + " --checkpoint " + quoted(kCheckpoint) +
                                             " --roi 200,150,200,200 --json");
  ASSERT_EQ(roi.status, 0) << roi.err;
  const Json parsed = Json::parse(roi.out);  // (a loop over a temporary's member would dangle)
  for (const Json& g : parsed.at("grasps")) {
    EXPECT_GE(g["center"][0].get<double>(), 200);
    EXPECT_LE(g["center"][0].get<double>(), 400);
  }
  EXPECT_EQ(testing::run_tool("predict_grasp",
                              image + " --checkpoint " + quoted(kCheckpoint) + " --roi 1,2,3")
                .status,
            2);
  EXPECT_EQ(testing::run_tool("predict_grasp", image).status, 2);  // no checkpoint
  const testing::ToolRun bad = testing::run_tool(
      "predict_grasp", image + " --checkpoint " + quoted(kCornell / "pcd0100cpos.txt"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("pcd0100cpos.txt"), std::string::npos) << bad.err;
}

TEST_F(CheckpointTools, EvaluateIouNeedsExactlyOneSource) {
  EXPECT_EQ(testing::run_tool("evaluate_iou", "--data " + quoted(kCornell)).status, 2);
  EXPECT_EQ(
      testing::run_tool("evaluate_iou", "--data " + quoted(kCornell) + " --checkpoint " +
                                            quoted(kCheckpoint) + " --predictions " + quoted(dir_))
          .status,
      2);
}

TEST_F(CheckpointTools, DocumentationExampleRuns) {
  const std::string command = std::string(VQG_BINARY_DIR) + "/examples/example_detect_grasps " +
                              quoted(kCheckpoint) + " " + quoted(kCornell / "pcd0100r.png") + " 2";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[512];
  std::string out;
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  EXPECT_EQ(pclose(pipe), 0);
  EXPECT_NE(out.find("centre ["), std::string::npos) << out;
}

}  // namespace vqgrasp
