// GR-ConvNet3 (Kumra, Joshi, Sahin 2020; skumra/robotic-grasping's GenerativeResnet): a 9x9 conv
// and two 4x4 stride-2 convs down to a quarter of the input, five residual blocks, two 4x4
// stride-2 transposed convs with output padding and a 9x9 transposed conv back up, batch norm and
// ReLU after each of the first five convs; four 2x2 heads, each behind its own dropout. Names as
// there (conv1, bn1, ..., res1.conv1, ..., pos_output), so skumra's released file loads; weights
// xavier_uniform, biases PyTorch's default, as there.
#pragma once

#include <array>
#include <memory>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/nn/batch_norm2d.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"
#include "vqgrasp/nn/dropout.hpp"

namespace vqgrasp::models {

struct GRConvNet3Options {
  std::int64_t input_channels = 4;  ///< skumra's RGB-D (depth first, then R, G, B)
  std::int64_t channels = 32;       ///< skumra's channel_size; the released Cornell net has 16
  double dropout = 0.1;             ///< each head's dropout probability (0: none)
};

class GRConvNet3 : public GraspModel {
 public:
  GRConvNet3(const GRConvNet3Options& options, Generator& gen);
  /// x [N, C, H, W] with H, W divisible by 4 -> maps [N, 1, H, W].
  grasp::NetworkMaps<Tensor> forward(const Tensor& x) override;

  std::string name() const override { return "grconvnet3"; }
  std::string options_json() const override;
  std::int64_t input_channels() const override { return options_.input_channels; }
  const GRConvNet3Options& options() const { return options_; }

 private:
  GRConvNet3Options options_;
  std::shared_ptr<nn::Conv2d> conv1_, conv2_, conv3_;
  std::shared_ptr<nn::BatchNorm2d> bn1_, bn2_, bn3_, bn4_, bn5_;
  std::vector<std::shared_ptr<nn::Layer>> residual_;
  std::shared_ptr<nn::ConvTranspose2d> conv4_, conv5_, conv6_;
  std::array<std::shared_ptr<nn::Dropout>, 4> dropout_;
};

}  // namespace vqgrasp::models
