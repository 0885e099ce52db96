// train_rggcnn2's reports, built by the library: the loss history as JSON, the run summary and
// the loss chart (with the validation accuracy below when there is one).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "small_run.hpp"
#include "support/scratch_folder.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/report.hpp"

namespace vqgrasp::train {
namespace {
namespace fs = std::filesystem;

std::vector<EpochRecord> two_phases() {
  return {{"pretrain", 1, 0.5, 10, 1.5, {{"perplexity", 12.5}, {"codes_used", 0.25}}},
          {"grasp", 1, 0.25, 4, 0.75, {}},
          {"grasp", 2, 0.125, 4, 0.5, {{"width", 0.0625}}}};
}

TEST(TrainingReport, HistoryJsonHasOneObjectPerEpochAndTotalsPerPhase) {
  std::vector<EpochRecord> history = two_phases();
  history[0].train_seconds = 1.25;
  history[1].train_seconds = 0.5;
  history[2].train_seconds = 0.5;
  const std::string compact = history_json(history);
  EXPECT_EQ(compact.find('\n'), std::string::npos);
  const nlohmann::json all = nlohmann::json::parse(compact);
  const nlohmann::json& j = all["epochs"];
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["phase"], "pretrain");
  EXPECT_EQ(j[2]["epoch"], 2);
  EXPECT_DOUBLE_EQ(j[1]["mean_loss"].get<double>(), 0.25);
  EXPECT_EQ(j[0]["images"], 10);
  EXPECT_DOUBLE_EQ(j[2]["seconds"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j[0]["train_seconds"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(j[0]["metrics"]["perplexity"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j[0]["metrics"]["codes_used"].get<double>(), 0.25);
  EXPECT_TRUE(j[1]["metrics"].empty());
  EXPECT_DOUBLE_EQ(j[2]["metrics"]["width"].get<double>(), 0.0625);
  // Per phase: wall time, images and images per second of the training steps alone.
  const nlohmann::json& grasp = all["phases"]["grasp"];
  EXPECT_EQ(grasp["epochs"], 2);
  EXPECT_EQ(grasp["images"], 8);
  EXPECT_DOUBLE_EQ(grasp["seconds"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(grasp["images_per_second"].get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(all["phases"]["pretrain"]["images_per_second"].get<double>(), 8.0);
  EXPECT_EQ(nlohmann::json::parse(history_json(history, 2)), all);
  EXPECT_NE(history_json(history, 2).find("\n  \""), std::string::npos);
}

// A history read back from its JSON is the same history (what resuming a run relies on).
TEST(TrainingReport, HistoryReadsBackFromItsJson) {
  std::vector<EpochRecord> history = two_phases();
  history[2].train_seconds = 0.1;
  const std::vector<EpochRecord> back = history_from_json(history_json(history), "h.json");
  ASSERT_EQ(back.size(), history.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].phase, history[i].phase);
    EXPECT_EQ(back[i].epoch, history[i].epoch);
    EXPECT_EQ(back[i].mean_loss, history[i].mean_loss);
    EXPECT_EQ(back[i].images, history[i].images);
    EXPECT_EQ(back[i].seconds, history[i].seconds);
    EXPECT_EQ(back[i].train_seconds, history[i].train_seconds);
    for (const auto& [name, value] : history[i].metrics) EXPECT_EQ(back[i].metric(name), value);
    EXPECT_EQ(back[i].metrics.size(), history[i].metrics.size());
  }
  EXPECT_THROW(history_from_json("[1, 2]", "h.json"), FileError);
  EXPECT_THROW(history_from_json("{\"epochs\": [{\"phase\": 1}]}", "h.json"), FileError);
}

TEST(TrainingReport, RunSummaryNamesTheCheckpointTheSharesAndTheImages) {
  const data::GraspDataset& dataset = small_dataset();
  TrainingRun run;
  run.partition.labelled = {0, 2};
  run.partition.unlabelled = {1, 3, 4};
  run.validation = {5};
  run.history = two_phases();
  TrainOptions options;
  options.model = "rggcnn2";
  options.labelled_ratio = 0.4;
  const nlohmann::json j = nlohmann::json::parse(
      run_summary_json(run, options, dataset, "runs/x/rggcnn2.safetensors", 7));
  EXPECT_EQ(j["checkpoint"], "runs/x/rggcnn2.safetensors");
  EXPECT_EQ(j["model"], "rggcnn2");
  EXPECT_DOUBLE_EQ(j["labelled_ratio"].get<double>(), 0.4);
  EXPECT_EQ(j["labelled_images"], 2);
  EXPECT_EQ(j["unlabelled_images"], 3);
  EXPECT_EQ(j["held_out_images"], 7);
  const auto name = [&dataset](std::size_t i) { return dataset[i].name; };
  EXPECT_EQ(j["labelled_names"], nlohmann::json({name(0), name(2)}));
  EXPECT_EQ(j["unlabelled_names"], nlohmann::json({name(1), name(3), name(4)}));
  EXPECT_EQ(j["validation_names"], nlohmann::json({name(5)}));
  EXPECT_NE(name(0), name(2));
  EXPECT_EQ(j["history"], nlohmann::json::parse(history_json(run.history))["epochs"]);
}

TEST(TrainingReport, LossChartIsAPng) {
  const fs::path path = vqgrasp::testing::process_scratch_folder() / "vqgrasp-test-loss-chart.png";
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
  const fs::path path =
      vqgrasp::testing::process_scratch_folder() / "vqgrasp-test-validated-chart.png";
  save_loss_chart(path, history, "ggcnn2", 1.0);
  const cv::Mat chart = cv::imread(path.string(), cv::IMREAD_COLOR);
  fs::remove(path);
  EXPECT_EQ(chart.cols, 800);
  EXPECT_EQ(chart.rows, 900);
  // The two plots share one epoch axis: the same left edge and width, one above the other,
  // though their tick labels and legends differ in width.
  std::vector<cv::Rect> plots;
  draw_loss_chart(history, "ggcnn2", 1.0, &plots);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(plots[0].x, plots[1].x);
  EXPECT_EQ(plots[0].width, plots[1].width);
  EXPECT_GE(plots[1].y, plots[0].y + plots[0].height);
  EXPECT_LE(plots[1].y + plots[1].height, 900);
}

}  // namespace
}  // namespace vqgrasp::train
