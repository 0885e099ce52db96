// The same tiny training run with one thread and with two (and its evaluation by evaluate_iou):
// the per-epoch losses and metrics, the final weights and the evaluation's results are the same
// bits. (The conv kernels sum in a fixed order whatever the team; see src/core/conv_kernels.cpp.)
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "training_tool.hpp"

namespace vqgrasp::testing {
namespace {
namespace fs = std::filesystem;

// The JSON without what measures time.
nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : j.items())
      if (key.find("second") == std::string::npos) out[key] = without_timings(value);
    return out;
  }
  if (j.is_array())
    for (auto& e : j) e = without_timings(e);
  return j;
}

TEST(ThreadCounts, OneAndTwoThreadsTrainAndEvaluateAlike) {
  nlohmann::json reports[2], evaluations[2];
  std::vector<float> weights[2];
  for (int threads : {1, 2}) {
    const fs::path dir = fresh_folder("threads" + std::to_string(threads));
    const ToolRun run = run_tool("train_rggcnn2", tiny_run_arguments(dir, threads) + " --json");
    ASSERT_EQ(run.status, 0) << run.err;
    reports[threads - 1] = without_timings(nlohmann::json::parse(run.out).at("history"));
    weights[threads - 1] = tensor_values(dir / "last.safetensors");
    const ToolRun evaluation =
        run_tool("evaluate_iou", "--data " + quoted(tiny_dataset()) + " --checkpoint " +
                                     quoted(dir) + " --json --threads " + std::to_string(threads));
    ASSERT_EQ(evaluation.status, 0) << evaluation.err;
    evaluations[threads - 1] = without_timings(nlohmann::json::parse(evaluation.out));
  }
  EXPECT_EQ(reports[0], reports[1]);
  EXPECT_EQ(weights[0], weights[1]);
  EXPECT_EQ(evaluations[0], evaluations[1]);
}

}  // namespace
}  // namespace vqgrasp::testing
