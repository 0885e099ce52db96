// ReLU layer, as torch.nn.ReLU.
#pragma once

#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

class ReLU : public Layer {
 public:
  ReLU() : Layer("ReLU") {}
  Tensor forward(const Tensor& x) override;
};

}  // namespace vqgrasp::nn
