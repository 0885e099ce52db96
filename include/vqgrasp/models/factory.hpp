// Builds a model by name (one of models/registry.hpp's) from options given as a JSON object
// (missing keys take the defaults; unknown keys are an error).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/models/registry.hpp"

namespace vqgrasp::models {

/// Throws ValueError naming an unknown model or option. Weights are drawn from Generator(seed).
std::shared_ptr<Model> make_model(const std::string& name, const std::string& options_json = "{}",
                                  std::uint64_t seed = 0);

}  // namespace vqgrasp::models
