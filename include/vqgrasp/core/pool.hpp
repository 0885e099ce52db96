// max_pool2d with autodiff, as torch.nn.functional.max_pool2d (ceil_mode false; padded positions
// never win). The gradient goes to the first maximum of each window.
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

struct MaxPool2dOptions {
  std::int64_t kernel_size = 2;
  std::int64_t stride = 0;  ///< 0 means kernel_size, as PyTorch's default
  std::int64_t padding = 0;
  std::int64_t dilation = 1;
};

/// x [N, C, H, W] -> [N, C, Ho, Wo], Ho = (H + 2p - d (k - 1) - 1) / s + 1.
Tensor max_pool2d(const Tensor& x, const MaxPool2dOptions& options = {});

}  // namespace vqgrasp
