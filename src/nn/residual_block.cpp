// The VQ-VAE's residual blocks and stack.
#include "vqgrasp/nn/residual_block.hpp"

#include <string>

#include "vqgrasp/core/elementwise.hpp"

namespace vqgrasp::nn {

ResidualBlock::ResidualBlock(const ResidualBlockOptions& o, Generator& gen)
    : Layer("ResidualBlock") {
  conv1_ = register_module(
      "conv1",
      std::make_shared<Conv2d>(
          Conv2dOptions(o.channels, o.hidden_channels, 3).with_padding(1).with_bias(false), gen));
  conv2_ = register_module(
      "conv2", std::make_shared<Conv2d>(
                   Conv2dOptions(o.hidden_channels, o.channels, 1).with_bias(false), gen));
}

Tensor ResidualBlock::forward(const Tensor& x) {
  return x + (*conv2_)(relu((*conv1_)(relu(x))));
}

ResidualStack::ResidualStack(const ResidualStackOptions& o, Generator& gen)
    : Layer("ResidualStack") {
  for (std::int64_t i = 0; i < o.blocks; ++i)
    blocks_.push_back(
        register_module(std::to_string(i), std::make_shared<ResidualBlock>(o.block, gen)));
}

Tensor ResidualStack::forward(const Tensor& x) {
  Tensor y = x;
  for (auto& block : blocks_) y = (*block)(y);
  return relu(y);
}

}  // namespace vqgrasp::nn
