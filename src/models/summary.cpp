// Model summary: a traced no-grad forward pass, printed as text or JSON.
#include "vqgrasp/models/summary.hpp"

#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/core/autograd.hpp"

namespace vqgrasp::models {

ModelSummary summarize(Model& model, std::int64_t height, std::int64_t width) {
  ModelSummary s;
  s.model = model.name();
  s.input_shape = {1, model.input_channels(), height, width};
  s.total_parameters = model.parameter_count();
  const bool was_training = model.is_training();
  model.eval();
  {
    autograd::NoGradGuard no_grad;
    nn::ShapeTrace trace;
    model.forward_outputs(Tensor::zeros(s.input_shape));
    s.layers = trace.calls();
  }
  model.train(was_training);
  return s;
}

std::string format_summary(const ModelSummary& s) {
  std::size_t name_width = 5, type_width = 4;
  for (const nn::TracedCall& c : s.layers) {
    name_width = std::max(name_width, c.path.size());
    type_width = std::max(type_width, c.type.size());
  }
  std::ostringstream out;
  out << s.model << " for input " << shape_string(s.input_shape) << "\n";
  const auto row = [&](const std::string& name, const std::string& type, const std::string& shape,
                       const std::string& params) {
    out << std::left << std::setw(static_cast<int>(name_width) + 2) << name
        << std::setw(static_cast<int>(type_width) + 2) << type << std::setw(22) << shape
        << std::right << std::setw(10) << params << "\n";
  };
  row("layer", "type", "output shape", "parameters");
  for (const nn::TracedCall& c : s.layers)
    row(c.path, c.type, shape_string(c.output_shape), std::to_string(c.parameters));
  out << "total parameters: " << s.total_parameters << "\n";
  return out.str();
}

std::string summary_json(const ModelSummary& s) {
  nlohmann::json layers = nlohmann::json::array();
  for (const nn::TracedCall& c : s.layers)
    layers.push_back({{"name", c.path},
                      {"type", c.type},
                      {"output_shape", c.output_shape},
                      {"parameters", c.parameters}});
  return nlohmann::json{{"model", s.model},
                        {"input_shape", s.input_shape},
                        {"layers", layers},
                        {"total_parameters", s.total_parameters}}
      .dump();
}

}  // namespace vqgrasp::models
