// Loading named tensors (a checkpoint's weights) into a module's parameters and buffers, with a
// report of every mismatch: missing names, unexpected names and wrong shapes.
#pragma once

#include <string>

#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

/// Copies each tensor of `tensors` into the parameter or buffer of `module` with the same dotted
/// name (values only; the module's tensors keep their identity and requires_grad). All names
/// must match both ways and all shapes must agree; otherwise throws ValueError starting with
/// `source` (a file name) and listing every mismatch, and leaves the module unchanged.
void load_state(Module& module, const NamedTensors& tensors, const std::string& source);

/// The same check and copy for any named destinations (an optimiser's state, say); `owner`
/// names what they belong to in the message.
void load_named(const NamedTensors& destinations, const NamedTensors& tensors,
                const std::string& source, const std::string& owner);

/// The tensors of `tensors` whose names start with `prefix`, with the prefix removed.
NamedTensors strip_prefix(const NamedTensors& tensors, const std::string& prefix);

}  // namespace vqgrasp::nn
