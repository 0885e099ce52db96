// import_checkpoint: a PyTorch checkpoint of dougsm/ggcnn's GG-CNN or GG-CNN2 (a state dict, in
// either of torch.save's formats) or skumra/robotic-grasping's GR-ConvNet3 (a pickled module) as
// a vqgrasp checkpoint, with the preprocessing those networks were trained with (depth 300 x 300;
// RGB-D 224 x 224), read without PyTorch and without running the file's code.
// evaluate_iou, predict_grasp and plan_grasp then use it like any trained checkpoint.
#include <iostream>
#include <nlohmann/json.hpp>

#include "tool_app.hpp"
#include "vqgrasp/detect/checkpoint_conversion.hpp"
#include "vqgrasp/support/error.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{
      "Import a PyTorch checkpoint of dougsm/ggcnn's GG-CNN or GG-CNN2 or "
      "skumra/robotic-grasping's GR-ConvNet3",
      "import_checkpoint"};
  models::TorchImportOptions options;
  std::string input, output, dilations = "2,4";
  bool json = false;
  app.add_option("--model", options.model, "ggcnn, ggcnn2 or grconvnet3")
      ->required()
      ->check(CLI::IsMember({"ggcnn", "ggcnn2", "grconvnet3"}));
  app.add_option("--dilations", dilations, "GGCNN2's two dilations (not stored in the weights)");
  app.add_option("input", input, "the PyTorch file (.pt, legacy or zip format)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("output", output, "the vqgrasp checkpoint to write (.safetensors)")->required();
  app.add_flag("--json", json, "print one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    const std::vector<double> d = tools::parse_number_list(dilations, "--dilations");
    if (d.size() != 2 || d[0] < 1 || d[1] < 1 || d[0] != static_cast<std::int64_t>(d[0]) ||
        d[1] != static_cast<std::int64_t>(d[1]))
      throw UsageError("--dilations: two whole numbers of at least 1, like 2,4");
    options.dilations = {static_cast<std::int64_t>(d[0]), static_cast<std::int64_t>(d[1])};
    const auto model = detect::import_checkpoint(input, output, options);
    std::size_t values = 0;
    for (const auto& [name, p] : model->named_parameters()) values += p.numel();
    if (json)
      std::cout << nlohmann::json{{"model", model->name()},
                                  {"options", nlohmann::json::parse(model->options_json())},
                                  {"parameters", values},
                                  {"checkpoint", output}}
                       .dump()
                << "\n";
    else
      std::cout << "import_checkpoint: " << model->name() << " " << model->options_json() << ", "
                << values << " parameters -> " << output << "\n";
    return 0;
  });
}
