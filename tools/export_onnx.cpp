// export_onnx: a vqgrasp checkpoint as an ONNX file for other runtimes (ONNX Runtime, TensorRT,
// OpenCV's DNN), for inputs of one size, with the checkpoint's model, options and preprocessing
// (input kind, crop and input size, width scale, normalisation) as the file's metadata. Every
// model exports: GGCNN, GGCNN2, GR-ConvNet3, RGGCNN, RGGCNN2 and the VQ-VAE.
#include <iostream>

#include "tool_app.hpp"
#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/onnx_export.hpp"
#include "vqgrasp/support/error.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{"Export a vqgrasp checkpoint as an ONNX file", "export_onnx"};
  std::string input, output;
  int size = 0;
  app.add_option("checkpoint", input, "the vqgrasp checkpoint (.safetensors)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("output", output, "the ONNX file to write")->required();
  app.add_option("--size", size,
                 "input height and width (default: the checkpoint's input size, else 300)")
      ->check(CLI::Range(16, 2048));
  return tools::run_tool(app, argc, argv, [&] {
    models::CheckpointInfo info;
    const auto model = models::load_model(input, &info);
    const data::StoredPreprocessing stored = data::read_preprocessing(info.extra, input);
    if (size == 0) size = stored.input_size.value_or(300);
    std::vector<std::pair<std::string, std::string>> metadata = {
        {"model", model->name()}, {"options", model->options_json()}};
    for (const char* key : {"input", "crop_size", "input_size", "width_scale", "normalisation",
                            data::kWidthCalibrationKey})
      if (const auto it = info.extra.find(key); it != info.extra.end())
        metadata.emplace_back(key, it->second);
    models::export_onnx(*model, {1, model->input_channels(), size, size}, output, metadata);
    std::cout << "export_onnx: " << model->name() << " on [1, " << model->input_channels() << ", "
              << size << ", " << size << "] -> " << output << "\n";
    return 0;
  });
}
