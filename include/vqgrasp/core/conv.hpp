// conv2d and conv_transpose2d with autodiff, meaning what torch.nn.functional's ops mean
// (groups = 1, square stride, padding and dilation). Shapes:
//   conv2d:           x [N, C, H, W], weight [O, C, KH, KW], bias [O] or undefined -> [N, O, Ho,
//   Wo]
//                     Ho = (H + 2p - d (KH - 1) - 1) / s + 1
//   conv_transpose2d: x [N, C, H, W], weight [C, O, KH, KW], bias [O] or undefined -> [N, O, Ho,
//   Wo]
//                     Ho = (H - 1) s - 2p + d (KH - 1) + output_padding + 1
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

struct Conv2dOptions {
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t dilation = 1;
};

struct ConvTranspose2dOptions {
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t output_padding = 0;  ///< must be smaller than stride or dilation, as in PyTorch
  std::int64_t dilation = 1;
};

Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias,
              const Conv2dOptions& options = {});

Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias,
                        const ConvTranspose2dOptions& options = {});

}  // namespace vqgrasp
