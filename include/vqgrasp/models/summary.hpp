// Model summary: each module call's output shape for one input image and the parameters each
// module owns, then the total, as text (last line "total parameters: N") or one JSON object.
#pragma once

#include <string>
#include <vector>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/nn/trace.hpp"

namespace vqgrasp::models {

struct ModelSummary {
  std::string model;
  Shape input_shape;
  std::vector<nn::TracedCall> layers;  ///< in the order their outputs are produced
  std::int64_t total_parameters = 0;
};

/// Runs one no-grad forward pass in eval mode on a zero image [1, C, height, width] (restoring
/// the training flag afterwards).
ModelSummary summarize(Model& model, std::int64_t height = 300, std::int64_t width = 300);

/// One line per layer (path, type, output shape, parameters), then "total parameters: N".
std::string format_summary(const ModelSummary& summary);
/// {"model", "input_shape", "layers": [{"name", "type", "output_shape", "parameters"}],
///  "total_parameters"}.
std::string summary_json(const ModelSummary& summary);

}  // namespace vqgrasp::models
