// UpsamplingBilinear2d layer, as torch.nn.UpsamplingBilinear2d: bilinear resize by a scale
// factor with align_corners true.
#pragma once

#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

class UpsamplingBilinear2d : public Layer {
 public:
  explicit UpsamplingBilinear2d(double scale_factor = 2.0);
  /// x [N, C, H, W] -> [N, C, floor(H s), floor(W s)].
  Tensor forward(const Tensor& x) override;
  double scale_factor() const { return scale_factor_; }

 private:
  double scale_factor_;
};

}  // namespace vqgrasp::nn
