// ResidualBlock and ResidualStack of the VQ-VAE (van den Oord et al. 2017, as in DeepMind's
// Sonnet example): block(x) = x + conv1x1(relu(conv3x3(relu(x)))), both convs without bias; a
// stack applies its blocks in order and then a ReLU.
#pragma once

#include <memory>

#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

struct ResidualBlockOptions {
  std::int64_t channels = 128;        ///< input and output channels
  std::int64_t hidden_channels = 32;  ///< channels between the two convolutions
};

class ResidualBlock : public Layer {
 public:
  ResidualBlock(const ResidualBlockOptions& options, Generator& gen);
  /// x [N, channels, H, W] -> same shape.
  Tensor forward(const Tensor& x) override;

 private:
  std::shared_ptr<Conv2d> conv1_;  ///< 3x3, padding 1, channels -> hidden
  std::shared_ptr<Conv2d> conv2_;  ///< 1x1, hidden -> channels
};

struct ResidualStackOptions {
  ResidualBlockOptions block;
  std::int64_t blocks = 2;
};

/// Children "0", "1", ... (the blocks); the final ReLU has no parameters.
class ResidualStack : public Layer {
 public:
  ResidualStack(const ResidualStackOptions& options, Generator& gen);
  Tensor forward(const Tensor& x) override;

 private:
  std::vector<std::shared_ptr<ResidualBlock>> blocks_;
};

}  // namespace vqgrasp::nn
