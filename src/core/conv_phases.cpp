// backward_image for strided windows, split by output phase. With stride s (dilation 1), the
// image pixels whose (row mod s, column mod s) are the same take their sums from the same taps:
// row Y gets the taps i = r, r + s, r + 2s, ... with r = (Y + padding) mod s. Each of the s x s
// phases is therefore a stride-1 product with a sub-kernel of about (k / s)^2 taps, whose result
// goes straight to its own pixels: no column buffer of every tap, no scatter-add, no two tasks
// writing the same pixel (so the result does not depend on the thread count). For GGCNN's
// 9x9 stride-3 transposed convolution, the inner dimension of each product grows from its 16
// input channels to 16 x 9, and the buffer per output pixel shrinks from 32 x 81 values to 144.
//
// The phases' products are either a GEMM of the gathered column values each tap reads
// (phase_backward_image) or, for wider windows of few channels, the direct kernel's stride-1
// convolution of the column gradient, shifted by each phase's own rows and columns, whose rows
// are interleaved into whole image rows (phase_direct_backward_image).
//
// The forward of a strided window splits the other way: the image's s x s phases become s^2 x C
// channels of a stride-1 image, read by a sub-kernel of ceil(k / s)^2 taps, which the direct
// kernel sums without a column buffer (phase_forward).
#include <algorithm>
#include <cstring>
#include <vector>

#include "conv_kernels.hpp"
#include "vqgrasp/core/tensor.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::kernels {
namespace {
using ConstMatrix = Eigen::Map<const RowMatrixXf>;
using Matrix = Eigen::Map<RowMatrixXf>;

constexpr std::int64_t kGatherBufferBytes = 384 * 1024;

// One phase along one axis: image positions a, a + s, a + 2s, ... (count of them), which take
// the taps first_tap + m s for m < taps, tap m reading column position q + offset - m for the
// phase's q-th position.
struct AxisPhase {
  std::int64_t a = 0, count = 0, first_tap = 0, taps = 0, offset = 0;
};

AxisPhase axis_phase(std::int64_t a, std::int64_t stride, std::int64_t padding, std::int64_t kernel,
                     std::int64_t image_size) {
  AxisPhase p;
  p.a = a;
  p.count = a < image_size ? (image_size - a + stride - 1) / stride : 0;
  p.first_tap = (a + padding) % stride;
  p.taps = p.first_tap < kernel ? (kernel - p.first_tap + stride - 1) / stride : 0;
  p.offset = (a + padding - p.first_tap) / stride;
  return p;
}

// One (row phase, column phase): its sub-kernel [image channels, column channels x taps].
struct Phase {
  AxisPhase row, col;
  RowMatrixXf weight;
  std::int64_t depth() const { return weight.cols(); }
};

std::vector<Phase> make_phases(const ConvGeometry& g, const float* weight) {
  std::vector<Phase> phases;
  for (std::int64_t a = 0; a < g.stride; ++a)
    for (std::int64_t b = 0; b < g.stride; ++b) {
      Phase p;
      p.row = axis_phase(a, g.stride, g.padding, g.kernel_height, g.image_height);
      p.col = axis_phase(b, g.stride, g.padding, g.kernel_width, g.image_width);
      if (p.row.count == 0 || p.col.count == 0) continue;
      const std::int64_t taps = p.row.taps * p.col.taps;
      p.weight.resize(g.image_channels, g.column_channels * taps);
      for (std::int64_t c = 0; c < g.image_channels; ++c)
        for (std::int64_t o = 0; o < g.column_channels; ++o)
          for (std::int64_t m = 0; m < p.row.taps; ++m)
            for (std::int64_t l = 0; l < p.col.taps; ++l) {
              const std::int64_t i = p.row.first_tap + m * g.stride;
              const std::int64_t j = p.col.first_tap + l * g.stride;
              p.weight(c, (o * p.row.taps + m) * p.col.taps + l) =
                  weight[((o * g.image_channels + c) * g.kernel_height + i) * g.kernel_width + j];
            }
      phases.push_back(std::move(p));
    }
  return phases;
}

struct Task {
  std::size_t phase;
  std::int64_t n, q_begin, q_end;
};

std::int64_t rows_per_task(const Phase& p) {
  const std::int64_t row_bytes = std::max<std::int64_t>(p.depth(), 1) * p.col.count * 4;
  return std::clamp<std::int64_t>(kGatherBufferBytes / row_bytes, 1, p.row.count);
}

// gathered [column channels x taps, (q_end - q_begin) x col.count]: the column values each tap
// of the phase reads, 0 outside.
void gather(const ConvGeometry& g, const float* columns, const Phase& p, const Task& t,
            float* gathered) {
  const std::int64_t width = p.col.count, size = (t.q_end - t.q_begin) * width;
  const float* image_columns = columns + t.n * g.column_channels * g.column_plane();
  for (std::int64_t o = 0; o < g.column_channels; ++o)
    for (std::int64_t m = 0; m < p.row.taps; ++m)
      for (std::int64_t l = 0; l < p.col.taps; ++l) {
        float* dst = gathered + ((o * p.row.taps + m) * p.col.taps + l) * size;
        // Positions x of the phase reading column x + shift, inside [0, column_width).
        const std::int64_t shift = p.col.offset - l;
        const std::int64_t x_begin = std::clamp<std::int64_t>(-shift, 0, width);
        const std::int64_t x_end = std::clamp<std::int64_t>(g.column_width - shift, x_begin, width);
        for (std::int64_t q = t.q_begin; q < t.q_end; ++q, dst += width) {
          const std::int64_t y = q + p.row.offset - m;
          if (y < 0 || y >= g.column_height) {
            std::fill(dst, dst + width, 0.0f);
            continue;
          }
          const float* src = image_columns + (o * g.column_height + y) * g.column_width + shift;
          std::fill(dst, dst + x_begin, 0.0f);
          std::memcpy(dst + x_begin, src + x_begin, sizeof(float) * (x_end - x_begin));
          std::fill(dst + x_end, dst + width, 0.0f);
        }
      }
}
}  // namespace

bool phase_backward_image_applies(const ConvGeometry& g) {
  // With fewer image channels the phases' products have too few rows: the VQ-VAE's last
  // transposed convolution (64 -> 3 channels) measured 3x slower than im2col's.
  return g.stride > 1 && g.dilation == 1 && g.image_channels >= 8;
}

void phase_backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                          float* image_grad) {
  const std::vector<Phase> phases = make_phases(g, weight);
  std::vector<Task> tasks;
  std::int64_t largest = 0;  // of a task's gathered buffer
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const Phase& p = phases[k];
    if (p.depth() == 0) continue;
    const std::int64_t rows = rows_per_task(p);
    largest = std::max(largest, p.depth() * rows * p.col.count);
    for (std::int64_t n = 0; n < g.batch; ++n)
      for (std::int64_t q = 0; q < p.row.count; q += rows)
        tasks.push_back({k, n, q, std::min(q + rows, p.row.count)});
  }
  // A phase without taps (a kernel smaller than the stride) leaves its pixels at 0.
  std::fill(image_grad, image_grad + g.batch * g.image_size(), 0.0f);
#pragma omp parallel num_threads(num_threads())
  {
    keep_gemm_on_this_thread();
    std::vector<float> gathered(static_cast<std::size_t>(largest));
    std::vector<float> sums;
#pragma omp for schedule(dynamic)
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const Task& t = tasks[k];
      const Phase& p = phases[t.phase];
      const std::int64_t size = (t.q_end - t.q_begin) * p.col.count;
      gather(g, column_grad, p, t, gathered.data());
      sums.resize(static_cast<std::size_t>(g.image_channels * size));
      Matrix(sums.data(), g.image_channels, size).noalias() =
          p.weight * ConstMatrix(gathered.data(), p.depth(), size);
      for (std::int64_t c = 0; c < g.image_channels; ++c) {
        const float* src = sums.data() + c * size;
        float* plane = image_grad + (t.n * g.image_channels + c) * g.image_height * g.image_width;
        for (std::int64_t q = t.q_begin; q < t.q_end; ++q) {
          float* row = plane + (p.row.a + q * g.stride) * g.image_width + p.col.a;
          for (std::int64_t x = 0; x < p.col.count; ++x) row[x * g.stride] = *src++;
        }
      }
    }
  }
}

namespace {
constexpr std::int64_t kDirectBandBytes = 256 * 1024;  // a task's input band and output rows

// One phase of backward_image as a stride-1 convolution for the direct kernel: its image is the
// column gradient, its output the phase's pixels [image channels][row.count][col.count], and its
// window the phase's sub-kernel flipped (tap m of the phase reads column q + offset - m, so the
// flipped window's first tap reads q - (taps - 1 - offset)).
DirectWindow direct_window(const ConvGeometry& g, const AxisPhase& row, const AxisPhase& col,
                           const float* weight) {
  ConvGeometry w;
  w.image_channels = g.column_channels;
  w.image_height = g.column_height;
  w.image_width = g.column_width;
  w.column_channels = g.image_channels;
  w.column_height = row.count;
  w.column_width = col.count;
  w.kernel_height = row.taps;
  w.kernel_width = col.taps;
  std::vector<float> flipped(static_cast<std::size_t>(w.column_channels * w.patch_size()));
  float* f = flipped.data();
  for (std::int64_t c = 0; c < g.image_channels; ++c)
    for (std::int64_t o = 0; o < g.column_channels; ++o)
      for (std::int64_t m = row.taps - 1; m >= 0; --m)
        for (std::int64_t l = col.taps - 1; l >= 0; --l) {
          const std::int64_t i = row.first_tap + m * g.stride, j = col.first_tap + l * g.stride;
          *f++ = weight[((o * g.image_channels + c) * g.kernel_height + i) * g.kernel_width + j];
        }
  return make_direct_window(w, row.taps - 1 - row.offset, col.taps - 1 - col.offset,
                            flipped.data());
}

// The phases of one phase row a: its column phases b = 0 .. s - 1, a window for each that has
// taps, and the rows of a task (its input band and the row's outputs within kDirectBandBytes).
struct DirectPhaseRow {
  AxisPhase row;
  std::vector<AxisPhase> cols;
  std::vector<DirectWindow> windows;  // of cols[b], empty where it has no taps
  std::int64_t rows_per_task = 1;
};

DirectPhaseRow direct_phase_row(const ConvGeometry& g, std::int64_t a, const float* weight) {
  DirectPhaseRow r;
  r.row = axis_phase(a, g.stride, g.padding, g.kernel_height, g.image_height);
  std::int64_t band_row = 0, fixed = 0;
  for (std::int64_t b = 0; b < g.stride; ++b) {
    r.cols.push_back(axis_phase(b, g.stride, g.padding, g.kernel_width, g.image_width));
    const AxisPhase& col = r.cols.back();
    if (r.row.taps == 0 || col.taps == 0 || col.count == 0) {
      r.windows.emplace_back();
      continue;
    }
    r.windows.push_back(direct_window(g, r.row, col, weight));
    const std::int64_t one = direct_band_floats(r.windows.back(), 1);
    band_row = std::max(band_row, direct_band_floats(r.windows.back(), 2) - one);
    fixed = std::max(fixed, one);
  }
  // one band of R rows holds fixed + (R - 1) band_row floats, the outputs R per_row - band_row
  const std::int64_t per_row = band_row + g.image_channels * g.image_width;
  r.rows_per_task = std::clamp<std::int64_t>((kDirectBandBytes / 4 - fixed + band_row) / per_row, 1,
                                             std::max<std::int64_t>(r.row.count, 1));
  return r;
}
}  // namespace

// Measured (docs/performance.md, 2026-12-23): with AVX-512's three-vector tiles, faster than the
// gathered GEMM for the 9x9 and 5x5 windows of GGCNN's transposed convolutions and strided layers
// (8-32 channels; 1.2-1.5x), level for its 3x3 ones (1 to 4 taps a phase) and slower for the
// VQ-VAE's 4x4 128 -> 64 (0.9x); with AVX2's one-vector tiles slower or level everywhere
// (0.7-1.0x).
bool phase_direct_backward_image_applies(const ConvGeometry& g) {
  return EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32 && phase_backward_image_applies(g) &&
         g.column_channels <= 32 && g.kernel_height * g.kernel_width >= 25;
}

void phase_direct_backward_image(const ConvGeometry& g, const float* column_grad,
                                 const float* weight, float* image_grad) {
  std::vector<DirectPhaseRow> phase_rows;
  std::vector<Task> tasks;
  std::int64_t band_floats = 0, out_floats = 0;
  for (std::int64_t a = 0; a < std::min(g.stride, g.image_height); ++a) {
    phase_rows.push_back(direct_phase_row(g, a, weight));
    const DirectPhaseRow& r = phase_rows.back();
    for (const DirectWindow& w : r.windows)
      band_floats = std::max(band_floats, direct_band_floats(w, r.rows_per_task));
    out_floats = std::max(out_floats, g.image_channels * r.rows_per_task * g.image_width);
    for (std::int64_t n = 0; n < g.batch; ++n)
      for (std::int64_t q = 0; q < r.row.count; q += r.rows_per_task)
        tasks.push_back({phase_rows.size() - 1, n, q, std::min(q + r.rows_per_task, r.row.count)});
  }
#pragma omp parallel num_threads(num_threads())
  {
    std::vector<float> band(static_cast<std::size_t>(band_floats));
    std::vector<float> out(static_cast<std::size_t>(out_floats));
    std::vector<const float*> sums(static_cast<std::size_t>(g.stride));
#pragma omp for schedule(dynamic)
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const Task& t = tasks[k];
      const DirectPhaseRow& r = phase_rows[t.phase];
      const std::int64_t rows = t.q_end - t.q_begin;
      // Each column phase's sums [image channels][rows][col.count], one after the other.
      float* next = out.data();
      for (std::size_t b = 0; b < r.cols.size(); ++b) {
        sums[b] = nullptr;
        if (r.windows[b].packed.empty()) continue;
        const std::int64_t size = rows * r.cols[b].count;
        direct_band(r.windows[b], column_grad + t.n * g.column_channels * g.column_plane(), nullptr,
                    t.q_begin, t.q_end, band.data(), next, size);
        sums[b] = next;
        next += g.image_channels * size;
      }
      // Interleaved into whole image rows, each pixel written once (0 where no tap reaches).
      for (std::int64_t c = 0; c < g.image_channels; ++c)
        for (std::int64_t q = t.q_begin; q < t.q_end; ++q) {
          float* pixels = image_grad +
                          ((t.n * g.image_channels + c) * g.image_height + r.row.a + q * g.stride) *
                              g.image_width;
          for (std::size_t b = 0; b < r.cols.size(); ++b) {
            const std::int64_t count = r.cols[b].count;
            const float* src =
                sums[b] != nullptr ? sums[b] + (c * rows + q - t.q_begin) * count : nullptr;
            for (std::int64_t x = 0; x < count; ++x)
              pixels[static_cast<std::int64_t>(b) + x * g.stride] = src != nullptr ? src[x] : 0.0f;
          }
        }
    }
  }
}

namespace {
// The stride-1 convolution a strided forward becomes: channel (a s + b) C + c of its image is
// image channel c at rows a - padding, a - padding + s, ... and columns b - padding, ...; its
// window is ceil(k / s) taps high and wide, the taps past the kernel's edge zero.
ConvGeometry phase_forward_geometry(const ConvGeometry& g) {
  ConvGeometry p = g;
  p.batch = 1;
  p.image_channels = g.image_channels * g.stride * g.stride;
  p.kernel_height = (g.kernel_height + g.stride - 1) / g.stride;
  p.kernel_width = (g.kernel_width + g.stride - 1) / g.stride;
  p.image_height = g.column_height + p.kernel_height - 1;
  p.image_width = g.column_width + p.kernel_width - 1;
  p.stride = 1;
  p.padding = 0;
  return p;
}

// Calls visit(weight index, phase weight index) for every tap of the kernel: weight
// [O][C][KH][KW] against the phase geometry's [O][s^2 C][ceil(KH / s)][ceil(KW / s)] (whose taps
// past the kernel's edge no tap maps to).
template <typename Visit>
void for_each_phase_tap(const ConvGeometry& g, const ConvGeometry& p, Visit&& visit) {
  for (std::int64_t o = 0; o < g.column_channels; ++o)
    for (std::int64_t c = 0; c < g.image_channels; ++c)
      for (std::int64_t i = 0; i < g.kernel_height; ++i)
        for (std::int64_t j = 0; j < g.kernel_width; ++j) {
          const std::int64_t channel =
              ((i % g.stride) * g.stride + j % g.stride) * g.image_channels + c;
          visit(
              ((o * g.image_channels + c) * g.kernel_height + i) * g.kernel_width + j,
              ((o * p.image_channels + channel) * p.kernel_height + i / g.stride) * p.kernel_width +
                  j / g.stride);
        }
}

// One image's phases into `phased` [s^2 C][p.image_height][p.image_width], 0 outside the image.
void split_phases(const ConvGeometry& g, const ConvGeometry& p, const float* image, float* phased) {
#pragma omp parallel for num_threads(num_threads()) schedule(static)
  for (std::int64_t channel = 0; channel < p.image_channels; ++channel) {
    const std::int64_t c = channel % g.image_channels, phase = channel / g.image_channels;
    const std::int64_t a = phase / g.stride, b = phase % g.stride;
    const std::int64_t x_offset = b - g.padding;
    std::int64_t x_begin, x_end;
    valid_range(x_offset, g.stride, g.image_width, p.image_width, x_begin, x_end);
    for (std::int64_t u = 0; u < p.image_height; ++u) {
      float* dst = phased + (channel * p.image_height + u) * p.image_width;
      const std::int64_t iy = u * g.stride + a - g.padding;
      if (iy < 0 || iy >= g.image_height) {
        std::fill(dst, dst + p.image_width, 0.0f);
        continue;
      }
      const float* src = image + (c * g.image_height + iy) * g.image_width + x_offset;
      std::fill(dst, dst + x_begin, 0.0f);
      for (std::int64_t v = x_begin; v < x_end; ++v) dst[v] = src[v * g.stride];
      std::fill(dst + x_end, dst + p.image_width, 0.0f);
    }
  }
}
}  // namespace

// Measured (docs/performance.md): faster than im2col's for GGCNN's 9x9 and 5x5 strided windows
// (1.1-1.8x) and slower for the 3x3 and 4x4 ones, whose phase kernels have only 1 to 4 taps.
bool phase_forward_applies(const ConvGeometry& g) {
  return g.stride > 1 && g.dilation == 1 && g.column_channels >= 8 &&
         g.kernel_height * g.kernel_width >= 25;
}

void phase_forward(const ConvGeometry& g, const float* image, const float* weight,
                   const float* bias, float* columns) {
  const ConvGeometry p = phase_forward_geometry(g);
  std::vector<float> phase_weight(static_cast<std::size_t>(g.column_channels * p.patch_size()),
                                  0.0f);
  for_each_phase_tap(g, p, [&](std::int64_t w, std::int64_t pw) {
    phase_weight[static_cast<std::size_t>(pw)] = weight[w];
  });
  std::vector<float> phased(static_cast<std::size_t>(p.image_size()));
  for (std::int64_t n = 0; n < g.batch; ++n) {
    split_phases(g, p, image + n * g.image_size(), phased.data());
    direct_forward(p, phased.data(), phase_weight.data(), bias,
                   columns + n * g.column_channels * g.column_plane());
  }
}

// Measured: faster than im2col's only where the stride divides the window, so that no tap of the
// phase kernel is a zero (GGCNN's 9x9 stride-3 transposed convolution: 1.3x), and the phases
// give many channels; slower (0.4-0.7x) for the 5x5 stride-2 windows and 4x4 ones.
bool phase_backward_weight_applies(const ConvGeometry& g) {
  return phase_forward_applies(g) && g.kernel_height % g.stride == 0 &&
         g.kernel_width % g.stride == 0 && g.image_channels >= 16;
}

void phase_backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                           float* weight_grad) {
  const ConvGeometry p = phase_forward_geometry(g);
  std::vector<float> phased(static_cast<std::size_t>(p.image_size()));
  std::vector<float> phase_grad(static_cast<std::size_t>(g.column_channels * p.patch_size()), 0.0f);
  for (std::int64_t n = 0; n < g.batch; ++n) {
    split_phases(g, p, image + n * g.image_size(), phased.data());
    direct_add_weight_gradient(p, phased.data(),
                               column_grad + n * g.column_channels * g.column_plane(),
                               phase_grad.data());
  }
  for_each_phase_tap(g, p, [&](std::int64_t w, std::int64_t pw) {
    weight_grad[w] = phase_grad[static_cast<std::size_t>(pw)];
  });
}

}  // namespace vqgrasp::kernels
