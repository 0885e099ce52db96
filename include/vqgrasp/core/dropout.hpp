// dropout with autodiff, as torch.nn.functional.dropout in training: each element is zeroed with
// probability p and the others are scaled by 1 / (1 - p), so the expectation is unchanged; the
// gradient goes through the same mask.
#pragma once

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// x of any shape, p in [0, 1] (1 zeroes everything); the mask is drawn from `gen`, 32 random
/// bits per element in row-major order. ValueError for p outside [0, 1].
Tensor dropout(const Tensor& x, float p, Generator& gen);

}  // namespace vqgrasp
