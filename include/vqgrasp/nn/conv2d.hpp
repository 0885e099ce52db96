// Conv2d layer, as torch.nn.Conv2d (groups 1, zero padding): weight [out, in, k, k], bias [out].
#pragma once

#include "vqgrasp/nn/conv_layer.hpp"

namespace vqgrasp::nn {

struct Conv2dOptions : ConvOptions<Conv2dOptions> {
  using ConvOptions::ConvOptions;
};

class Conv2d : public ConvLayer {
 public:
  /// Draws the initial weights from `gen`.
  Conv2d(const Conv2dOptions& options, Generator& gen);
  /// x [N, in, H, W] -> [N, out, Ho, Wo].
  Tensor forward(const Tensor& x) override;
  const Conv2dOptions& options() const { return options_; }

 private:
  Conv2dOptions options_;
};

}  // namespace vqgrasp::nn
