// batch_norm2d with autodiff, as torch.nn.functional.batch_norm on [N, C, H, W]: each channel is
// normalised by the batch's mean and biased variance (training) or by the running statistics
// (evaluation), then scaled and shifted. In training the running statistics move toward the
// batch's (its unbiased variance, as PyTorch) by `momentum`, in place.
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

struct BatchNormOptions {
  bool batch_statistics = true;  ///< normalise by the batch's statistics, else the running ones
  bool update_running = true;    ///< with batch statistics: update running_mean and running_var
  float momentum = 0.1f;
  float eps = 1e-5f;
};

/// x [N, C, H, W]; weight, bias, running_mean and running_var [C] (the last two are updated in
/// place, never differentiated) -> [N, C, H, W]. ShapeError for other shapes; ValueError for
/// batch statistics over a single value per channel (as PyTorch).
Tensor batch_norm2d(const Tensor& x, const Tensor& weight, const Tensor& bias, Tensor running_mean,
                    Tensor running_var, const BatchNormOptions& options = {});

}  // namespace vqgrasp
