// upsample_bilinear2d with autodiff, as torch.nn.functional.interpolate(mode="bilinear"):
// align_corners true maps corner pixel centres onto each other (nn.UpsamplingBilinear2d), false
// maps pixel edges (half-pixel offsets, sources clamped at 0).
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// x [N, C, H, W] -> [N, C, out_height, out_width].
Tensor upsample_bilinear2d(const Tensor& x, std::int64_t out_height, std::int64_t out_width,
                           bool align_corners);

/// Output floor(H * scale) x floor(W * scale); with align_corners false the source coordinate
/// uses 1 / scale, as PyTorch does when given a scale factor.
Tensor upsample_bilinear2d(const Tensor& x, double scale_factor, bool align_corners);

}  // namespace vqgrasp
