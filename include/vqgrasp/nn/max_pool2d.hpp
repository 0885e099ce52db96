// MaxPool2d layer, as torch.nn.MaxPool2d (stride defaults to the kernel size).
#pragma once

#include "vqgrasp/core/pool.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

class MaxPool2d : public Layer {
 public:
  explicit MaxPool2d(const MaxPool2dOptions& options = {});
  Tensor forward(const Tensor& x) override;
  const MaxPool2dOptions& options() const { return options_; }

 private:
  MaxPool2dOptions options_;
};

}  // namespace vqgrasp::nn
