// Builds an optimiser by name ("adam", "sgd") from its options as a JSON object — what a
// checkpoint stores as "optimizer" and "optimizer_options" — so training can resume.
#pragma once

#include <memory>
#include <string>

#include "vqgrasp/optim/optimizer.hpp"

namespace vqgrasp::optim {

/// Missing keys take the defaults; an unknown name or key, or a wrong type, throws ValueError.
/// Adam keys: lr, betas ([beta1, beta2]), eps, weight_decay. SGD keys: lr, momentum, dampening,
/// weight_decay, nesterov.
std::unique_ptr<Optimizer> make_optimizer(const std::string& name, nn::NamedTensors parameters,
                                          const std::string& options_json = "{}");

}  // namespace vqgrasp::optim
