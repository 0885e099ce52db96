// max_pool2d: forward keeps the winning index of each window when a gradient may be asked for
// (none under NoGradGuard or for inputs without grad); backward scatters to it. GGCNN2's 2x2
// windows run on an input's twin (layout_twin.hpp) where its layout blocks channels.
#include "vqgrasp/core/pool.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "layout_twin.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

namespace {
// Whether v takes a window from best: the larger wins, and NaN wins and stays, as in PyTorch.
inline bool beats(float v, float best) {
  return v > best || std::isnan(v);
}

// The winner of one window at `origin` (row-major offset in its plane) whose every tap is inside
// the plane: `k` x `k` taps `d` apart, scanned as the bounds-checked loop scans them. Kernel is
// k when it is 0, else a constant the compiler unrolls.
template <int Kernel>
inline void unpadded_window(const float* in, std::int64_t origin, std::int64_t W, std::int64_t k,
                            std::int64_t d, float& best, std::int64_t& best_index) {
  const std::int64_t taps = Kernel > 0 ? Kernel : k;
  best = in[origin];
  best_index = origin;
  for (std::int64_t i = 0; i < taps; ++i)
    for (std::int64_t j = 0; j < taps; ++j) {
      const std::int64_t at = origin + i * d * W + j * d;
      const float v = in[at];
      if (beats(v, best)) {
        best = v;
        best_index = at;
      }
    }
}

// max by the same rule, branch-free, so a loop of it vectorises.
inline float nan_max(float a, float b) {
  return beats(a, b) ? a : b;
}

// Values only (no winner to keep) of 2x2 windows, stride 2, no padding: GGCNN2's inference.
void pool_2x2_values(const float* in, std::int64_t W, std::int64_t Ho, std::int64_t Wo,
                     float* out) {
  for (std::int64_t oy = 0; oy < Ho; ++oy) {
    const float* r0 = in + 2 * oy * W;
    const float* r1 = r0 + W;
    float* o = out + oy * Wo;
    for (std::int64_t ox = 0; ox < Wo; ++ox)
      o[ox] = nan_max(nan_max(r0[2 * ox], r0[2 * ox + 1]), nan_max(r1[2 * ox], r1[2 * ox + 1]));
  }
}

// Values and winners (offsets from `first`) of the same windows, tracked for the backward: the
// scan order of unpadded_window, without branches, so that random data mispredicts none.
void pool_2x2_winners(const float* in, std::int64_t W, std::int64_t Ho, std::int64_t Wo,
                      std::int64_t first, float* out, std::int64_t* winners) {
  for (std::int64_t oy = 0; oy < Ho; ++oy) {
    const std::int64_t row = 2 * oy * W;
    for (std::int64_t ox = 0; ox < Wo; ++ox) {
      const std::int64_t origin = row + 2 * ox;
      float best = in[origin];
      std::int64_t best_index = origin;
      for (const std::int64_t at : {origin + 1, origin + W, origin + W + 1}) {
        const bool wins = beats(in[at], best);
        best = wins ? in[at] : best;
        best_index = wins ? at : best_index;
      }
      out[oy * Wo + ox] = best;
      winners[oy * Wo + ox] = first + best_index;
    }
  }
}
// Adds the op to an open op trace: ONNX's MaxPool.
void trace_pool(const Tensor& x, const Tensor& out, std::int64_t k, std::int64_t s, std::int64_t p,
                std::int64_t d) {
  if (!op_trace::active()) return;
  using op_trace::Attribute;
  op_trace::record(
      {"MaxPool",
       {{x}},
       out,
       {Attribute::of_ints("kernel_shape", {k, k}), Attribute::of_ints("strides", {s, s}),
        Attribute::of_ints("pads", {p, p, p, p}), Attribute::of_ints("dilations", {d, d})}});
}

// The same windows over a twin whose layout blocks channels (layout_twin.hpp): each block plane's
// pixels hold `lanes` channels side by side, scanned in unpadded_window's order lane by lane.
// Winners are offsets into the twin's values; padded lanes pool their zeros.
void pool_2x2_blocked(const float* in, std::int64_t W, std::int64_t Ho, std::int64_t Wo,
                      std::int64_t lanes, std::int64_t first, float* out, std::int64_t* winners) {
  for (std::int64_t oy = 0; oy < Ho; ++oy)
    for (std::int64_t ox = 0; ox < Wo; ++ox)
      for (std::int64_t l = 0; l < lanes; ++l) {
        const std::int64_t origin = (2 * oy * W + 2 * ox) * lanes + l;
        float best = in[origin];
        std::int64_t best_index = origin;
        for (const std::int64_t at :
             {origin + lanes, origin + W * lanes, origin + (W + 1) * lanes}) {
          const bool wins = beats(in[at], best);
          best = wins ? in[at] : best;
          best_index = wins ? at : best_index;
        }
        const std::int64_t o = (oy * Wo + ox) * lanes + l;
        out[o] = best;
        if (winners != nullptr) winners[o] = first + best_index;
      }
}

// Where a blocked twin's element `offset` of a [N, C, H, W] tensor is in the plain layout, or -1
// for a padded lane.
std::int64_t plain_offset(std::int64_t offset, const Shape& shape, std::int64_t lanes) {
  const std::int64_t C = shape[1], pixels = shape[2] * shape[3];
  const std::int64_t blocks = (C + lanes - 1) / lanes;
  const std::int64_t block_plane = offset / (pixels * lanes);
  const std::int64_t pixel = offset % (pixels * lanes) / lanes;
  const std::int64_t c = block_plane % blocks * lanes + offset % lanes;
  if (c >= C) return -1;
  return (block_plane / blocks * C + c) * pixels + pixel;
}

// The 2x2 windows of stride 2 over x's twin where its layout blocks channels, into a twin of that
// layout; the winners, where kept, offsets into x's twin. Undefined where x has no such twin.
Tensor max_pool_2x2_twin(const Tensor& x, std::int64_t Ho, std::int64_t Wo, bool tracked,
                         std::vector<std::int64_t>& winners) {
  const std::shared_ptr<const layout::Twin> twin = layout::twin_of(x);
  if (twin == nullptr || twin->channel_block() == 0) return Tensor();
  const std::int64_t lanes = twin->channel_block();
  const std::int64_t N = x.size(0), H = x.size(2), W = x.size(3);
  const std::int64_t planes = N * ((x.size(1) + lanes - 1) / lanes);
  const Shape shape{N, x.size(1), Ho, Wo};
  const std::shared_ptr<layout::Twin> out = twin->like(shape);
  if (tracked) winners.resize(static_cast<std::size_t>(out->floats()));
  const float* in = twin->values();
  float* po = out->values();
#pragma omp parallel for if (planes > 1)
  for (std::int64_t plane = 0; plane < planes; ++plane) {
    const std::int64_t o = plane * Ho * Wo * lanes;
    pool_2x2_blocked(in + plane * H * W * lanes, W, Ho, Wo, lanes, plane * H * W * lanes, po + o,
                     tracked ? winners.data() + o : nullptr);
  }
  return layout::deferred(shape, out);
}

// The backward of max_pool_2x2_twin: the output gradient scattered to the winners, into a twin
// of its layout where it has one that blocks channels, else into a plain tensor (each offset
// mapped to the plain layout, padded lanes left out).
Tensor max_pool_2x2_twin_backward(const Tensor& g, const std::vector<std::int64_t>& winners,
                                  const Shape& in_shape, std::int64_t lanes) {
  const std::shared_ptr<const layout::Twin> tg = layout::twin_of(g);
  if (tg != nullptr && tg->channel_block() == lanes) {
    const std::shared_ptr<layout::Twin> gx = tg->like(in_shape);
    std::fill(gx->values(), gx->values() + gx->floats(), 0.0f);
    const float* pg = tg->values();
    float* pgx = gx->values();
    for (std::size_t o = 0; o < winners.size(); ++o) pgx[winners[o]] += pg[o];
    return layout::deferred(in_shape, gx);
  }
  Tensor gx = Tensor::zeros(in_shape);
  const float* pg = g.data();
  float* pgx = gx.data();
  for (std::size_t o = 0; o < winners.size(); ++o) {
    const std::int64_t out = plain_offset(static_cast<std::int64_t>(o), g.shape(), lanes);
    if (out >= 0) pgx[plain_offset(winners[o], in_shape, lanes)] += pg[out];
  }
  return gx;
}
}  // namespace

Tensor max_pool2d(const Tensor& x, const MaxPool2dOptions& options) {
  profiler::Scope scope("max_pool2d");
  if (x.dim() != 4)
    throw ShapeError("max_pool2d: input must be 4-d, got shape " + shape_string(x.shape()));
  const std::int64_t k = options.kernel_size;
  const std::int64_t s = options.stride == 0 ? k : options.stride;
  const std::int64_t p = options.padding, d = options.dilation;
  if (k < 1 || s < 1 || d < 1 || p < 0 || 2 * p > k)
    throw ValueError("max_pool2d: need kernel, stride, dilation >= 1 and 0 <= padding <= kernel/2");
  const std::int64_t N = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  const std::int64_t span = d * (k - 1) + 1;
  if (H + 2 * p < span || W + 2 * p < span)
    throw ShapeError("max_pool2d: window larger than the padded input " + shape_string(x.shape()));
  const std::int64_t Ho = (H + 2 * p - span) / s + 1, Wo = (W + 2 * p - span) / s + 1;
  const bool tracked = autograd::any_requires_grad({x});
  auto winners = std::make_shared<std::vector<std::int64_t>>();
  if (k == 2 && s == 2 && d == 1 && p == 0) {
    if (const Tensor out = max_pool_2x2_twin(x, Ho, Wo, tracked, *winners); out.defined()) {
      const std::int64_t lanes = layout::twin_of(out)->channel_block();
      trace_pool(x, out, k, s, p, d);
      return autograd::record(
          out, "max_pool2d", {x},
          [winners, in_shape = x.shape(), lanes](const Tensor& g, const auto&) {
            return std::vector<Tensor>{max_pool_2x2_twin_backward(g, *winners, in_shape, lanes)};
          });
    }
  }
  Tensor out = Tensor::empty({N, C, Ho, Wo});
  if (tracked) winners->resize(static_cast<std::size_t>(out.numel()));
  std::int64_t* pw = winners->data();
  const float* px = x.data();
  float* po = out.data();
#pragma omp parallel for if (N * C > 1)
  for (std::int64_t plane = 0; plane < N * C; ++plane) {
    const float* in = px + plane * H * W;
    if (k == 2 && s == 2 && d == 1 && p == 0) {
      if (tracked) {
        pool_2x2_winners(in, W, Ho, Wo, plane * H * W, po + plane * Ho * Wo, pw + plane * Ho * Wo);
      } else {
        pool_2x2_values(in, W, Ho, Wo, po + plane * Ho * Wo);
      }
      continue;
    }
    for (std::int64_t oy = 0; oy < Ho; ++oy)
      for (std::int64_t ox = 0; ox < Wo; ++ox) {
        float best = -std::numeric_limits<float>::infinity();
        std::int64_t best_index = -1;
        if (p == 0) {  // every window inside the plane
          const std::int64_t origin = oy * s * W + ox * s;
          if (k == 2 && d == 1) {
            unpadded_window<2>(in, origin, W, k, d, best, best_index);
          } else {
            unpadded_window<0>(in, origin, W, k, d, best, best_index);
          }
        } else {
          for (std::int64_t i = 0; i < k; ++i) {
            const std::int64_t iy = oy * s - p + i * d;
            if (iy < 0 || iy >= H) continue;
            for (std::int64_t j = 0; j < k; ++j) {
              const std::int64_t ix = ox * s - p + j * d;
              if (ix < 0 || ix >= W) continue;
              const float v = in[iy * W + ix];
              if (best_index < 0 || beats(v, best)) {
                best = v;
                best_index = iy * W + ix;
              }
            }
          }
        }
        const std::int64_t o = (plane * Ho + oy) * Wo + ox;
        po[o] = best;
        if (tracked) pw[o] = plane * H * W + best_index;
      }
  }
  trace_pool(x, out, k, s, p, d);
  return autograd::record(out, "max_pool2d", {x},
                          [winners, in_shape = x.shape()](const Tensor& g, const auto&) {
                            Tensor gx = Tensor::zeros(in_shape);
                            const float* pg = g.data();
                            float* pgx = gx.data();
                            for (std::size_t o = 0; o < winners->size(); ++o)
                              pgx[(*winners)[o]] += pg[o];
                            return std::vector<Tensor>{gx};
                          });
}

}  // namespace vqgrasp
