// Gathering by index, with autodiff (what a VQ codebook lookup needs).
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// Entries of x along `dim` at the positions in the 1-d `index` (float-valued integers, as
/// argmin returns them): out.size(dim) == index.numel(). The gradient scatter-adds back, so a
/// position selected twice receives both gradients.
Tensor index_select(const Tensor& x, std::int64_t dim, const Tensor& index);

}  // namespace vqgrasp
