// Ops that rearrange elements, with autodiff: reshape (shares storage), permute, concat.
#pragma once

#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// Same elements in a new shape; one size may be -1 (inferred). Shares storage with x.
Tensor reshape(const Tensor& x, const Shape& shape);

/// Reorders the dims: output dim k is input dim order[k] (a copy, as contiguous() would give).
Tensor permute(const Tensor& x, const std::vector<std::int64_t>& order);

/// Joins tensors along `dim`; all other sizes must agree.
Tensor concat(const std::vector<Tensor>& tensors, std::int64_t dim);

}  // namespace vqgrasp
