// Sequential: registration under indices and the chained forward pass.
#include "vqgrasp/nn/sequential.hpp"

#include <string>

namespace vqgrasp::nn {

Sequential& Sequential::push_back(std::shared_ptr<Layer> layer) {
  layers_.push_back(register_module(std::to_string(layers_.size()), std::move(layer)));
  return *this;
}

Tensor Sequential::forward(const Tensor& x) {
  Tensor y = x;
  for (auto& layer : layers_) y = (*layer)(y);
  return y;
}

}  // namespace vqgrasp::nn
