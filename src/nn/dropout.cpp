// Dropout layer over the core's dropout op.
#include "vqgrasp/nn/dropout.hpp"

#include <string>

#include "vqgrasp/core/dropout.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

Dropout::Dropout(float p, Generator& gen) : Layer("Dropout"), p_(p), masks_(gen.next_u64()) {
  if (!(p >= 0.0f && p <= 1.0f))
    throw ValueError("Dropout: the probability must be in [0, 1], not " + std::to_string(p));
}

Tensor Dropout::forward(const Tensor& x) {
  return updates_buffers() && p_ > 0.0f ? dropout(x, p_, masks_) : x;
}

}  // namespace vqgrasp::nn
