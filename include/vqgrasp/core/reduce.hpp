// Reductions with autodiff: sum and mean over all elements or given dims (keepdim as in PyTorch),
// argmin over a dim, and sum_to, the reduction that undoes a broadcast.
#pragma once

#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// Sum of all elements: a 0-d tensor.
Tensor sum(const Tensor& x);
/// Sum over `dims` (negative counts from the end); keepdim keeps them as size 1.
Tensor sum(const Tensor& x, const std::vector<std::int64_t>& dims, bool keepdim = false);
Tensor mean(const Tensor& x);
Tensor mean(const Tensor& x, const std::vector<std::int64_t>& dims, bool keepdim = false);

/// Index of the smallest value along `dim` (the first one on ties, as PyTorch). Float32 is the
/// only dtype, so indices are stored as floats: exact below 2^24. Not differentiable.
Tensor argmin(const Tensor& x, std::int64_t dim, bool keepdim = false);

/// Sums `x` down to `shape`, which x's shape must broadcast from (the gradient of a broadcast).
Tensor sum_to(const Tensor& x, const Shape& shape);

}  // namespace vqgrasp
