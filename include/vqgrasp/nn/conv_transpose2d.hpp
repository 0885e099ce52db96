// ConvTranspose2d layer, as torch.nn.ConvTranspose2d (groups 1): weight [in, out, k, k] (IOHW),
// bias [out]; output size (H - 1) s - 2p + d (k - 1) + output_padding + 1.
#pragma once

#include "vqgrasp/nn/conv_layer.hpp"

namespace vqgrasp::nn {

struct ConvTranspose2dOptions : ConvOptions<ConvTranspose2dOptions> {
  using ConvOptions::ConvOptions;
  ConvTranspose2dOptions& with_output_padding(std::int64_t v) { return set(output_padding, v); }

  std::int64_t output_padding = 0;  ///< must be smaller than stride or dilation, as in PyTorch
};

class ConvTranspose2d : public ConvLayer {
 public:
  /// Draws the initial weights from `gen`.
  ConvTranspose2d(const ConvTranspose2dOptions& options, Generator& gen);
  /// x [N, in, H, W] -> [N, out, Ho, Wo].
  Tensor forward(const Tensor& x) override;
  const ConvTranspose2dOptions& options() const { return options_; }

 private:
  ConvTranspose2dOptions options_;
};

}  // namespace vqgrasp::nn
