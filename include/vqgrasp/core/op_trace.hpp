// An op trace for export: while a Trace is open in a thread, each op that other runtimes know
// (conv2d, conv_transpose2d, batch_norm2d in evaluation, relu, max_pool2d, upsample_bilinear2d,
// add, zero_pad, narrow) records one node in ONNX terms: its ONNX op type, its input and output
// tensors and its attributes; a layer made of other steps (the vector quantizer) records its own
// nodes, with a fresh tensor standing for each intermediate value. The ONNX exporter
// (models/onnx_export) turns a traced forward pass into a graph; a value that no traced op made is
// how it finds an op it cannot export. With no Trace open an op pays one pointer check.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::op_trace {

/// An ONNX node attribute: an int, a list of ints, a float or a string.
struct Attribute {
  enum class Kind { kInt, kInts, kFloat, kString };
  std::string name;
  Kind kind = Kind::kInts;
  std::vector<std::int64_t> ints;  ///< one value for kInt
  float f = 0.0f;
  std::string s;

  static Attribute of_int(std::string name, std::int64_t value);
  static Attribute of_ints(std::string name, std::vector<std::int64_t> values);
  static Attribute of_float(std::string name, float value);
  static Attribute of_string(std::string name, std::string value);
};

/// One input of a traced node: a tensor, a constant list of int64 (such as Resize's sizes), a
/// float constant computed for the graph (not a weight of the model), or an input left out
/// (ONNX's empty name).
struct Input {
  Input(const Tensor& t) : tensor(t) {}  // NOLINT(google-explicit-constructor): a node's inputs
  static Input int64s(std::vector<std::int64_t> values);
  static Input floats(const Tensor& values);
  static Input left_out();

  Tensor tensor;  ///< also the values of a float constant
  std::vector<std::int64_t> int64_constant;
  bool constant = false;        ///< int64_constant holds it
  bool float_constant = false;  ///< tensor holds it
  bool empty = false;

 private:
  Input() = default;
};

struct Node {
  std::string op_type;
  std::vector<Input> inputs;
  Tensor output;
  std::vector<Attribute> attributes;
};

/// Opens a trace in this thread for its lifetime (Error when one is open already).
class Trace {
 public:
  Trace();
  ~Trace();
  Trace(const Trace&) = delete;
  Trace& operator=(const Trace&) = delete;

  /// The nodes in the order the ops ran.
  const std::vector<Node>& nodes() const { return nodes_; }

 private:
  std::vector<Node> nodes_;
  friend void record(Node node);
};

/// Stops recording to this thread's open Trace for its lifetime: a layer that records its own
/// nodes for the steps it takes.
class Suspend {
 public:
  Suspend();
  ~Suspend();
  Suspend(const Suspend&) = delete;
  Suspend& operator=(const Suspend&) = delete;

 private:
  Trace* suspended_;
};

/// Whether a Trace is open in this thread.
bool active();
/// Adds `node` to this thread's open Trace (nothing when none is open).
void record(Node node);

}  // namespace vqgrasp::op_trace
