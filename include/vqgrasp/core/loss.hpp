// Loss functions with mean reduction, as torch.nn.functional defines them; both arguments are
// differentiable.
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// mean((input - target)^2). Shapes must match.
Tensor mse_loss(const Tensor& input, const Tensor& target);

/// mean of 0.5 d^2 / beta where |d| < beta, else |d| - 0.5 beta, with d = input - target.
Tensor smooth_l1_loss(const Tensor& input, const Tensor& target, float beta = 1.0f);

}  // namespace vqgrasp
