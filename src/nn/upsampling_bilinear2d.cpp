// UpsamplingBilinear2d layer over the core's upsample_bilinear2d op (align_corners true).
#include "vqgrasp/nn/upsampling_bilinear2d.hpp"

#include "vqgrasp/core/resize.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

UpsamplingBilinear2d::UpsamplingBilinear2d(double scale_factor)
    : Layer("UpsamplingBilinear2d"), scale_factor_(scale_factor) {
  if (!(scale_factor > 0.0)) throw ValueError("UpsamplingBilinear2d: scale factor must be > 0");
}

Tensor UpsamplingBilinear2d::forward(const Tensor& x) {
  return upsample_bilinear2d(x, scale_factor_, true);
}

}  // namespace vqgrasp::nn
