// conv2d and conv_transpose2d with autodiff, meaning what torch.nn.functional's ops mean
// (groups = 1, square stride, padding and dilation). Shapes (bias [O] or undefined):
// clang-format off
//   conv2d:           x [N, C, H, W], weight [O, C, KH, KW] -> [N, O, Ho, Wo]
//                     Ho = (H + 2p - d (KH - 1) - 1) / s + 1
//   conv_transpose2d: x [N, C, H, W], weight [C, O, KH, KW] -> [N, O, Ho, Wo]
//                     Ho = (H - 1) s - 2p + d (KH - 1) + output_padding + 1
// clang-format on
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// The geometry of conv2d (the layer nn::Conv2d takes nn::Conv2dOptions).
struct Conv2dParams {
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t dilation = 1;
};

/// The geometry of conv_transpose2d.
struct ConvTranspose2dParams {
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t output_padding = 0;  ///< must be smaller than stride or dilation, as in PyTorch
  std::int64_t dilation = 1;
};

Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias,
              const Conv2dParams& options = {});

Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias,
                        const ConvTranspose2dParams& options = {});

}  // namespace vqgrasp
