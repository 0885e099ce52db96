// Matrix product of 2-d tensors, with autodiff, on Eigen's GEMM.
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// [m, k] x [k, n] -> [m, n].
Tensor matmul(const Tensor& a, const Tensor& b);

/// The transpose of a 2-d tensor (a copy).
Tensor transpose(const Tensor& a);

}  // namespace vqgrasp
