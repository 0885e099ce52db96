// ONNX model files: a graph of nodes, its initializers (the weights), its inputs and outputs with
// their shapes, and metadata, written as ONNX's protobuf encoding by hand (IR version 7, opset 13;
// no protobuf library). Read back by other runtimes (OpenCV's DNN module in the tests).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/core/op_trace.hpp"

namespace vqgrasp::io {

/// A constant of the graph: float32 or int64 values of the given shape.
struct OnnxTensor {
  std::string name;
  std::vector<std::int64_t> dims;
  std::vector<float> floats;         ///< when not int64
  std::vector<std::int64_t> int64s;  ///< when int64
  bool int64 = false;
};

struct OnnxNode {
  std::string op_type, name;
  std::vector<std::string> inputs, outputs;  ///< "" for an optional input left out
  std::vector<op_trace::Attribute> attributes;
};

/// A float32 graph input or output with a fixed shape.
struct OnnxValue {
  std::string name;
  std::vector<std::int64_t> shape;
};

struct OnnxModel {
  std::string graph_name = "vqgrasp";
  std::vector<OnnxNode> nodes;  ///< in an order where each input is made before it is used
  std::vector<OnnxTensor> initializers;
  std::vector<OnnxValue> inputs, outputs;
  std::vector<std::pair<std::string, std::string>> metadata;  ///< metadata_props
};

/// The model's bytes in ONNX's protobuf encoding.
std::string encode_onnx(const OnnxModel& model);

/// Writes encode_onnx(model) to `path` atomically (FileError naming it when that fails).
void write_onnx(const std::filesystem::path& path, const OnnxModel& model);

}  // namespace vqgrasp::io
