// ReLU layer over the core's relu op.
#include "vqgrasp/nn/relu.hpp"

#include "vqgrasp/core/elementwise.hpp"

namespace vqgrasp::nn {

Tensor ReLU::forward(const Tensor& x) {
  return relu(x);
}

}  // namespace vqgrasp::nn
