// GGCNN (Morrison, Corke, Leitner 2018): three strided convs, three transposed convs, ReLU after
// each, four 2x2 heads; 300x300 in gives 300x300 out (another side is zero-padded to the next
// multiple of 12 and the maps cropped back). Names follow dougsm/ggcnn (conv1 ... convt3,
// pos_output ...); weights xavier_uniform, biases PyTorch's default, as there.
#pragma once

#include <array>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"

namespace vqgrasp::models {

struct GGCNNOptions {
  std::int64_t input_channels = 3;
  /// Output channels of conv1, conv2, conv3, convt1, convt2, convt3.
  std::array<std::int64_t, 6> filters = {32, 16, 8, 8, 16, 32};
};

class GGCNN : public GraspModel {
 public:
  GGCNN(const GGCNNOptions& options, Generator& gen);
  /// x [N, C, H, W] -> maps [N, 1, H, W].
  grasp::NetworkMaps<Tensor> forward(const Tensor& x) override;

  std::string name() const override { return "ggcnn"; }
  std::string options_json() const override;
  std::int64_t input_channels() const override { return options_.input_channels; }
  const GGCNNOptions& options() const { return options_; }

 private:
  GGCNNOptions options_;
  std::shared_ptr<nn::Conv2d> conv1_, conv2_, conv3_;
  std::shared_ptr<nn::ConvTranspose2d> convt1_, convt2_, convt3_;
};

}  // namespace vqgrasp::models
