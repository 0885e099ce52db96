// ONNX export of a model: its forward pass traced once (op_trace) on an input of a fixed shape, in
// evaluation mode, becomes an ONNX graph whose initializers are the model's parameters and
// buffers, named as in its checkpoints (with the constants some ops compute for the graph, such as
// the vector quantizer's), and whose outputs are named as forward_outputs names them ("pos",
// "cos", "sin", "width" for a grasp model; those the model exports, Model::exports_output); the
// graph input is "input".
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/io/onnx_file.hpp"
#include "vqgrasp/models/model.hpp"

namespace vqgrasp::models {

/// The graph of `model` (put in evaluation mode) on an input of `input_shape` [N, C, H, W], with
/// `metadata` as the model's metadata_props. Error naming the op when the forward pass uses an
/// op ONNX export does not know (only Conv, ConvTranspose, Relu, MaxPool, Resize and Add are).
io::OnnxModel onnx_graph(Model& model, const std::vector<std::int64_t>& input_shape,
                         const std::vector<std::pair<std::string, std::string>>& metadata = {});

/// Writes onnx_graph(...) to `path` atomically.
void export_onnx(Model& model, const std::vector<std::int64_t>& input_shape,
                 const std::filesystem::path& path,
                 const std::vector<std::pair<std::string, std::string>>& metadata = {});

}  // namespace vqgrasp::models
