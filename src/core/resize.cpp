// Bilinear up/down-sampling: per output row and column, two source indices and a weight, shared
// by the forward gather and the backward scatter.
#include "vqgrasp/core/resize.hpp"

#include <algorithm>
#include <cmath>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
struct Taps {
  std::vector<std::int64_t> low, high;
  std::vector<float> weight_high;  // weight of `high`; `low` gets 1 - weight_high
};

// PyTorch's area_pixel_compute_source_index for linear modes.
Taps make_taps(std::int64_t in, std::int64_t out, bool align_corners, double scale) {
  Taps t;
  for (std::int64_t o = 0; o < out; ++o) {
    double src;
    if (align_corners) {
      src = out > 1 ? static_cast<double>(o) * (in - 1) / (out - 1) : 0.0;
    } else {
      src = std::max(0.0, (o + 0.5) * scale - 0.5);
    }
    const auto lo = std::min(static_cast<std::int64_t>(std::floor(src)), in - 1);
    const std::int64_t hi = std::min(lo + 1, in - 1);
    t.low.push_back(lo);
    t.high.push_back(hi);
    t.weight_high.push_back(static_cast<float>(src - lo));
  }
  return t;
}

Tensor upsample(const Tensor& x, std::int64_t oh, std::int64_t ow, bool align_corners,
                double scale_h, double scale_w) {
  profiler::Scope scope("upsample_bilinear2d");
  if (x.dim() != 4)
    throw ShapeError("upsample_bilinear2d: input must be 4-d, got shape " +
                     shape_string(x.shape()));
  if (oh < 1 || ow < 1)
    throw ShapeError("upsample_bilinear2d: output size " + std::to_string(oh) + "x" +
                     std::to_string(ow) + " for input " + shape_string(x.shape()));
  const std::int64_t planes = x.size(0) * x.size(1), H = x.size(2), W = x.size(3);
  auto rows = std::make_shared<Taps>(make_taps(H, oh, align_corners, scale_h));
  auto cols = std::make_shared<Taps>(make_taps(W, ow, align_corners, scale_w));
  Tensor out = Tensor::empty({x.size(0), x.size(1), oh, ow});
  const float* px = x.data();
  float* po = out.data();
#pragma omp parallel for if (planes > 1)
  for (std::int64_t p = 0; p < planes; ++p) {
    const float* in = px + p * H * W;
    float* o = po + p * oh * ow;
    for (std::int64_t y = 0; y < oh; ++y) {
      const float wy = rows->weight_high[y];
      const float* r0 = in + rows->low[y] * W;
      const float* r1 = in + rows->high[y] * W;
      for (std::int64_t xx = 0; xx < ow; ++xx) {
        const float wx = cols->weight_high[xx];
        const std::int64_t c0 = cols->low[xx], c1 = cols->high[xx];
        o[y * ow + xx] =
            (1 - wy) * ((1 - wx) * r0[c0] + wx * r0[c1]) + wy * ((1 - wx) * r1[c0] + wx * r1[c1]);
      }
    }
  }
  if (op_trace::active()) {
    // ONNX's Resize to the output size maps coordinates by the size ratio; a scale factor whose
    // output size was rounded down maps them by the factor, which the sizes cannot say.
    if (!align_corners &&
        (scale_h != static_cast<double>(H) / oh || scale_w != static_cast<double>(W) / ow))
      throw Error(
          "ONNX export: upsample_bilinear2d by a scale factor that is not the ratio of "
          "the sizes (" +
          shape_string(x.shape()) + " to " + std::to_string(oh) + "x" + std::to_string(ow) + ")");
    using op_trace::Attribute;
    op_trace::record({"Resize",
                      {x, op_trace::Input::left_out(), op_trace::Input::left_out(),
                       op_trace::Input::int64s({x.size(0), x.size(1), oh, ow})},
                      out,
                      {Attribute::of_string("mode", "linear"),
                       Attribute::of_string("coordinate_transformation_mode",
                                            align_corners ? "align_corners" : "half_pixel")}});
  }
  return autograd::record(
      out, "upsample_bilinear2d", {x},
      [rows, cols, in_shape = x.shape(), planes, H, W, oh, ow](const Tensor& g, const auto&) {
        Tensor gx = Tensor::zeros(in_shape);
        const float* pg = g.data();
        float* pgx = gx.data();
#pragma omp parallel for if (planes > 1)
        for (std::int64_t p = 0; p < planes; ++p) {
          const float* gi = pg + p * oh * ow;
          float* go = pgx + p * H * W;
          for (std::int64_t y = 0; y < oh; ++y) {
            const float wy = rows->weight_high[y];
            float* r0 = go + rows->low[y] * W;
            float* r1 = go + rows->high[y] * W;
            for (std::int64_t xx = 0; xx < ow; ++xx) {
              const float wx = cols->weight_high[xx], v = gi[y * ow + xx];
              const std::int64_t c0 = cols->low[xx], c1 = cols->high[xx];
              r0[c0] += (1 - wy) * (1 - wx) * v;
              r0[c1] += (1 - wy) * wx * v;
              r1[c0] += wy * (1 - wx) * v;
              r1[c1] += wy * wx * v;
            }
          }
        }
        return std::vector<Tensor>{gx};
      });
}
}  // namespace

Tensor upsample_bilinear2d(const Tensor& x, std::int64_t out_height, std::int64_t out_width,
                           bool align_corners) {
  if (x.dim() != 4)
    throw ShapeError("upsample_bilinear2d: input must be 4-d, got shape " +
                     shape_string(x.shape()));
  return upsample(x, out_height, out_width, align_corners,
                  static_cast<double>(x.size(2)) / out_height,
                  static_cast<double>(x.size(3)) / out_width);
}

Tensor upsample_bilinear2d(const Tensor& x, double scale_factor, bool align_corners) {
  if (x.dim() != 4)
    throw ShapeError("upsample_bilinear2d: input must be 4-d, got shape " +
                     shape_string(x.shape()));
  if (!(scale_factor > 0)) throw ValueError("upsample_bilinear2d: scale factor must be positive");
  const auto oh = static_cast<std::int64_t>(std::floor(x.size(2) * scale_factor));
  const auto ow = static_cast<std::int64_t>(std::floor(x.size(3) * scale_factor));
  return upsample(x, oh, ow, align_corners, 1.0 / scale_factor, 1.0 / scale_factor);
}

}  // namespace vqgrasp
