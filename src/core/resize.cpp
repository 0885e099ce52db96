// Bilinear up/down-sampling: per output row and column, two source indices and a weight, shared
// by the forward gather and the backward scatter, on the plain layout or on a twin whose layout
// blocks channels (layout_twin.hpp).
#include "vqgrasp/core/resize.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "layout_twin.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/config.hpp"
#include "vqgrasp/support/error.hpp"

// A sanitizer's instrumentation keeps clang from vectorising the lanes' loops below, which it
// then warns of; they compute the same either way.
#if defined(__clang__) && VQG_SANITIZED
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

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

std::int64_t blocks(std::int64_t channels, std::int64_t lanes) {
  return (channels + lanes - 1) / lanes;
}

// Calls f with the lanes of a pixel: as a compile-time count where a twin's layout blocks
// channels by 16 or 8, so that the loops over them vectorise (the lanes never touch one another,
// and each lane's sums keep their order: the same bits), else as it is.
template <typename F>
void with_lanes(std::int64_t lanes, F f) {
  if (lanes == 16) return f(std::integral_constant<std::int64_t, 16>{});
  if (lanes == 8) return f(std::integral_constant<std::int64_t, 8>{});
  f(lanes);
}

// Calls f(o, a, b, c, d, wy, wx, n) for each output pixel of `planes` planes of H x W pixels of
// `lanes` values side by side (1: the plain layout; more: a twin whose layout blocks channels,
// layout_twin.hpp): o the offset of the output pixel's first lane, a, b, c, d those of its
// source pixels (low row: low and high column, then the high row's), wy and wx the weights of
// the high row and column, n the lanes (with_lanes). Planes run in parallel, pixels in order
// within one.
template <typename F>
void for_each_output(const Taps& rows, const Taps& cols, std::int64_t planes, std::int64_t H,
                     std::int64_t W, std::int64_t oh, std::int64_t ow, std::int64_t lanes, F f) {
  with_lanes(lanes, [&](auto n) {
#pragma omp parallel for if (planes > 1)
    for (std::int64_t p = 0; p < planes; ++p)
      for (std::int64_t y = 0; y < oh; ++y) {
        const std::int64_t r0 = (p * H + rows.low[y]) * W, r1 = (p * H + rows.high[y]) * W;
        for (std::int64_t xx = 0; xx < ow; ++xx) {
          const std::int64_t c0 = cols.low[xx], c1 = cols.high[xx];
          f(((p * oh + y) * ow + xx) * n, (r0 + c0) * n, (r0 + c1) * n, (r1 + c0) * n,
            (r1 + c1) * n, rows.weight_high[y], cols.weight_high[xx], n);
        }
      }
  });
}

// The forward: each lane of each output pixel from its four taps.
void gather(const Taps& rows, const Taps& cols, const float* in, float* out, std::int64_t planes,
            std::int64_t H, std::int64_t W, std::int64_t oh, std::int64_t ow, std::int64_t lanes) {
  for_each_output(rows, cols, planes, H, W, oh, ow, lanes,
                  [&](std::int64_t o, std::int64_t a, std::int64_t b, std::int64_t c,
                      std::int64_t d, float wy, float wx, auto n) {
#pragma omp simd
                    for (std::int64_t l = 0; l < n; ++l)
                      out[o + l] = (1 - wy) * ((1 - wx) * in[a + l] + wx * in[b + l]) +
                                   wy * ((1 - wx) * in[c + l] + wx * in[d + l]);
                  });
}

// The backward: each output's gradient added to its four taps, in the forward's order (two taps
// are one pixel at an edge: its lanes then take both additions in turn).
void scatter(const Taps& rows, const Taps& cols, const float* g, float* gx, std::int64_t planes,
             std::int64_t H, std::int64_t W, std::int64_t oh, std::int64_t ow, std::int64_t lanes) {
  for_each_output(rows, cols, planes, H, W, oh, ow, lanes,
                  [&](std::int64_t o, std::int64_t a, std::int64_t b, std::int64_t c,
                      std::int64_t d, float wy, float wx, auto n) {
#pragma omp simd
                    for (std::int64_t l = 0; l < n; ++l) {
                      const float v = g[o + l];
                      gx[a + l] += (1 - wy) * (1 - wx) * v;
                      gx[b + l] += (1 - wy) * wx * v;
                      gx[c + l] += wy * (1 - wx) * v;
                      gx[d + l] += wy * wx * v;
                    }
                  });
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
  const Shape out_shape{x.size(0), x.size(1), oh, ow};
  Tensor out;
  const std::shared_ptr<const layout::Twin> twin = layout::twin_of(x);
  if (twin != nullptr && twin->channel_block() > 0) {
    const std::int64_t lanes = twin->channel_block();
    const std::shared_ptr<layout::Twin> to = twin->like(out_shape);
    gather(*rows, *cols, twin->values(), to->values(), x.size(0) * blocks(x.size(1), lanes), H, W,
           oh, ow, lanes);
    out = layout::deferred(out_shape, to);
  } else {
    out = Tensor::empty(out_shape);
    gather(*rows, *cols, x.data(), out.data(), planes, H, W, oh, ow, 1);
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
        const std::shared_ptr<const layout::Twin> tg = layout::twin_of(g);
        if (tg != nullptr && tg->channel_block() > 0) {
          const std::int64_t lanes = tg->channel_block();
          const std::shared_ptr<layout::Twin> gx = tg->like(in_shape);
          std::fill(gx->values(), gx->values() + gx->floats(), 0.0f);
          scatter(*rows, *cols, tg->values(), gx->values(),
                  in_shape[0] * blocks(in_shape[1], lanes), H, W, oh, ow, lanes);
          return std::vector<Tensor>{layout::deferred(in_shape, gx)};
        }
        Tensor gx = Tensor::zeros(in_shape);
        scatter(*rows, *cols, g.data(), gx.data(), planes, H, W, oh, ow, 1);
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
