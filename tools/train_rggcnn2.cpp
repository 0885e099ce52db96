// train_rggcnn2: the two-phase trainer's command line. For now only `--describe NAME [--json]`,
// which prints a model's summary (each layer's output shape for a 300x300 input and its
// parameters, then "total parameters: N"); training itself is not built yet.
#include <iostream>

#include "tool_app.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/summary.hpp"
#include "vqgrasp/support/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Train RGGCNN2 and its baselines (for now: describe a model)", "train_rggcnn2"};
  std::string describe;
  std::string options = "{}";
  bool json = false;
  app.add_option("--describe", describe,
                 "Print the summary of a model: ggcnn, ggcnn2, vqvae, rggcnn or rggcnn2");
  app.add_option("--options", options, "Model options as a JSON object (with --describe)");
  app.add_flag("--json", json, "With --describe, print one JSON object");
  app.allow_extras();
  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    if (describe.empty() || !app.remaining().empty())
      throw vqgrasp::UsageError(
          "training is not built yet; only --describe NAME [--options JSON] [--json] works");
    std::shared_ptr<vqgrasp::models::Model> model;
    try {
      model = vqgrasp::models::make_model(describe, options);
    } catch (const vqgrasp::ValueError& e) {
      throw vqgrasp::UsageError(e.what());  // a bad model name or option is the caller's
    }
    const auto summary = vqgrasp::models::summarize(*model);
    if (json)
      std::cout << vqgrasp::models::summary_json(summary) << "\n";
    else
      std::cout << vqgrasp::models::format_summary(summary);
    return 0;
  });
}
