// train_rggcnn2's reports, built by the library: the loss history as JSON, the run summary and
// the loss chart (with the validation accuracy below when there is one).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "vqgrasp/train/report.hpp"

namespace vqgrasp::train {
namespace {
namespace fs = std::filesystem;

std::vector<EpochRecord> two_phases() {
  return {{"pretrain", 1, 0.5, 10, 1.5, {{"perplexity", 12.5}, {"codes_used", 0.25}}},
          {"grasp", 1, 0.25, 4, 0.75, {}},
          {"grasp", 2, 0.125, 4, 0.5, {{"width", 0.0625}}}};
}

TEST(TrainingReport, HistoryJsonHasOneObjectPerEpoch) {
  const std::string compact = history_json(two_phases());
  EXPECT_EQ(compact.find('\n'), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(compact);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["phase"], "pretrain");
  EXPECT_EQ(j[2]["epoch"], 2);
  EXPECT_DOUBLE_EQ(j[1]["mean_loss"].get<double>(), 0.25);
  EXPECT_EQ(j[0]["images"], 10);
  EXPECT_DOUBLE_EQ(j[2]["seconds"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j[0]["metrics"]["perplexity"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j[0]["metrics"]["codes_used"].get<double>(), 0.25);
  EXPECT_TRUE(j[1]["metrics"].empty());
  EXPECT_DOUBLE_EQ(j[2]["metrics"]["width"].get<double>(), 0.0625);
  EXPECT_EQ(nlohmann::json::parse(history_json(two_phases(), 2)), j);
  EXPECT_NE(history_json(two_phases(), 2).find("\n  {"), std::string::npos);
}

TEST(TrainingReport, RunSummaryNamesTheCheckpointAndTheShares) {
  TrainingRun run;
  run.partition.labelled = {0, 2};
  run.partition.unlabelled = {1, 3, 4};
  run.history = two_phases();
  TrainOptions options;
  options.model = "rggcnn2";
  options.labelled_ratio = 0.4;
  const nlohmann::json j =
      nlohmann::json::parse(run_summary_json(run, options, "runs/x/rggcnn2.safetensors", 7));
  EXPECT_EQ(j["checkpoint"], "runs/x/rggcnn2.safetensors");
  EXPECT_EQ(j["model"], "rggcnn2");
  EXPECT_DOUBLE_EQ(j["labelled_ratio"].get<double>(), 0.4);
  EXPECT_EQ(j["labelled_images"], 2);
  EXPECT_EQ(j["unlabelled_images"], 3);
  EXPECT_EQ(j["held_out_images"], 7);
  EXPECT_EQ(j["history"], nlohmann::json::parse(history_json(run.history)));
}

TEST(TrainingReport, LossChartIsAPng) {
  const fs::path path = fs::temp_directory_path() / "vqgrasp-test-loss-chart.png";
  save_loss_chart(path, two_phases(), "rggcnn2", 0.4);
  const cv::Mat chart = cv::imread(path.string(), cv::IMREAD_COLOR);
  fs::remove(path);
  EXPECT_EQ(chart.cols, 800);
  EXPECT_EQ(chart.rows, 500);
}

TEST(TrainingReport, ValidatedRunsGetAnAccuracyPanelBelowTheLosses) {
  std::vector<EpochRecord> history = two_phases();
  history[1].metrics = {{"val_accuracy", 0.5}, {"val_ci_low", 0.2}, {"val_ci_high", 0.8}};
  history[2].metrics = {{"val_accuracy", 0.75}, {"val_ci_low", 0.4}, {"val_ci_high", 0.9}};
  const fs::path path = fs::temp_directory_path() / "vqgrasp-test-validated-chart.png";
  save_loss_chart(path, history, "ggcnn2", 1.0);
  const cv::Mat chart = cv::imread(path.string(), cv::IMREAD_COLOR);
  fs::remove(path);
  EXPECT_EQ(chart.cols, 800);
  EXPECT_EQ(chart.rows, 900);
}

}  // namespace
}  // namespace vqgrasp::train
