// Tracing a model's forward pass into an ONNX graph.
#include "vqgrasp/models/onnx_export.hpp"

#include <unordered_map>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
using ValueNames = std::unordered_map<const TensorImpl*, std::string>;

io::OnnxTensor initializer(const std::string& name, const Tensor& t) {
  io::OnnxTensor out;
  out.name = name;
  out.dims = t.shape();
  out.floats = t.to_vector();
  return out;
}
}  // namespace

io::OnnxModel onnx_graph(Model& model, const std::vector<std::int64_t>& input_shape,
                         const std::vector<std::pair<std::string, std::string>>& metadata) {
  if (input_shape.size() != 4 || input_shape[1] != model.input_channels())
    throw ShapeError("ONNX export: the input must be [N, " +
                     std::to_string(model.input_channels()) + ", H, W], got " +
                     shape_string(input_shape));
  model.eval();
  const Tensor input = Tensor::zeros(input_shape);
  nn::NamedTensors outputs;
  std::vector<op_trace::Node> nodes;
  {
    autograd::NoGradGuard no_grad;
    op_trace::Trace trace;
    outputs = model.forward_outputs(input);
    nodes = trace.nodes();
  }

  io::OnnxModel graph;
  graph.graph_name = model.name();
  graph.metadata = metadata;
  graph.inputs.push_back({"input", input_shape});
  ValueNames names{{input.impl().get(), "input"}};
  // The weights, made initializers when a node first uses them.
  std::unordered_map<const TensorImpl*, std::pair<std::string, Tensor>> weights;
  for (const auto& [name, t] : model.named_parameters()) weights[t.impl().get()] = {name, t};
  for (const auto& [name, t] : model.named_buffers()) weights[t.impl().get()] = {name, t};
  ValueNames output_names;
  for (const auto& [name, t] : outputs) {
    if (!model.exports_output(name)) continue;
    output_names[t.impl().get()] = name;
    graph.outputs.push_back({name, t.shape()});
  }

  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const op_trace::Node& traced = nodes[k];
    io::OnnxNode node;
    node.op_type = traced.op_type;
    node.name = traced.op_type + "_" + std::to_string(k);
    node.attributes = traced.attributes;
    for (std::size_t i = 0; i < traced.inputs.size(); ++i) {
      const op_trace::Input& in = traced.inputs[i];
      if (in.empty) {
        node.inputs.push_back("");
      } else if (in.constant || in.float_constant) {
        const std::string name = node.name + "_input" + std::to_string(i);
        if (in.float_constant) {
          graph.initializers.push_back(initializer(name, in.tensor));
        } else {
          io::OnnxTensor c;
          c.name = name;
          c.dims = {static_cast<std::int64_t>(in.int64_constant.size())};
          c.int64s = in.int64_constant;
          c.int64 = true;
          graph.initializers.push_back(c);
        }
        node.inputs.push_back(name);
      } else if (const auto found = names.find(in.tensor.impl().get()); found != names.end()) {
        node.inputs.push_back(found->second);
      } else if (const auto weight = weights.find(in.tensor.impl().get());
                 weight != weights.end()) {
        graph.initializers.push_back(initializer(weight->second.first, weight->second.second));
        names[weight->first] = weight->second.first;
        node.inputs.push_back(weight->second.first);
      } else {
        throw Error("ONNX export of " + model.name() + ": input " + std::to_string(i) + " of " +
                    traced.op_type + " (node " + std::to_string(k) +
                    ") comes from an op ONNX export does not know (it knows Conv, "
                    "ConvTranspose, BatchNormalization, Relu, MaxPool, Resize, Add, Pad, Slice "
                    "and the vector quantizer)");
      }
    }
    const auto named = output_names.find(traced.output.impl().get());
    const std::string out = named != output_names.end() ? named->second : "t" + std::to_string(k);
    names[traced.output.impl().get()] = out;
    node.outputs.push_back(out);
    graph.nodes.push_back(std::move(node));
  }
  for (const auto& [name, t] : outputs)
    if (model.exports_output(name) &&
        (names.find(t.impl().get()) == names.end() || t.impl() == input.impl()))
      throw Error("ONNX export of " + model.name() + ": output '" + name +
                  "' comes from an op ONNX export does not know");
  return graph;
}

void export_onnx(Model& model, const std::vector<std::int64_t>& input_shape,
                 const std::filesystem::path& path,
                 const std::vector<std::pair<std::string, std::string>>& metadata) {
  io::write_onnx(path, onnx_graph(model, input_shape, metadata));
}

}  // namespace vqgrasp::models
