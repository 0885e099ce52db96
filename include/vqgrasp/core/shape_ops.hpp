// Ops that rearrange elements, with autodiff: reshape (shares storage), permute, concat, narrow,
// zero_pad.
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

/// torch.narrow as a copy: the `length` entries of `dim` from `start` on. ShapeError unless
/// 0 <= start and start + length <= x's size there.
Tensor narrow(const Tensor& x, std::int64_t dim, std::int64_t start, std::int64_t length);

/// `before` zeros, then x, then `after` zeros along `dim` (torch.nn.functional.pad's constant
/// mode for one dim). ShapeError for a negative count.
Tensor zero_pad(const Tensor& x, std::int64_t dim, std::int64_t before, std::int64_t after);

}  // namespace vqgrasp
