// export_onnx: a vqgrasp checkpoint as an ONNX file for other runtimes (ONNX Runtime, TensorRT,
// OpenCV's DNN), for inputs of one size, with the checkpoint's model, options and preprocessing
// (input kind, crop and input size, width scale, normalisation) as the file's metadata. Every
// model exports: GGCNN, GGCNN2, GR-ConvNet3, RGGCNN, RGGCNN2 and the VQ-VAE.
#include <iostream>

#include "tool_app.hpp"
#include "vqgrasp/detect/checkpoint_conversion.hpp"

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
    const detect::OnnxExport exported = detect::export_onnx_file(input, output, size);
    const std::vector<std::int64_t>& shape = exported.input_shape;
    std::cout << "export_onnx: " << exported.model << " on [" << shape[0] << ", " << shape[1]
              << ", " << shape[2] << ", " << shape[3] << "] -> " << output << "\n";
    return 0;
  });
}
