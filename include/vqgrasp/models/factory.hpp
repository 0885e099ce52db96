// Builds a model by name ("ggcnn", "ggcnn2", "vqvae", "rggcnn", "rggcnn2") from options given as
// a JSON object (missing keys take the defaults; unknown keys are an error).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vqgrasp/models/model.hpp"

namespace vqgrasp::models {

/// The names make_model accepts, in the order above.
const std::vector<std::string>& model_names();

/// Throws ValueError naming an unknown model or option. Weights are drawn from Generator(seed).
std::shared_ptr<Model> make_model(const std::string& name, const std::string& options_json = "{}",
                                  std::uint64_t seed = 0);

}  // namespace vqgrasp::models
