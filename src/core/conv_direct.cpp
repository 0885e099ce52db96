// Direct convolution for stride 1: no column buffer and no GEMM. Each output value is summed
// over its taps in registers: a tile of 8 output channels times up to 3 vectors of output
// columns, each input vector loaded once per tap for all the tile's channels. Threads take
// bands of output rows; each band first copies the input rows it reads into a zero-padded private
// buffer, so the inner loops have no bounds checks and no thread waits for another inside the call.
// The weight gradient is summed the same way: 8 output channels (4 with AVX2) times 3 taps of one
// window row in registers, over every output pixel, one task per (block of output channels, input
// channels).
#include <Eigen/Core>
#include <algorithm>
#include <cstring>
#include <vector>

#include "conv_kernels.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::kernels {
namespace {
using Packet = Eigen::internal::packet_traits<float>::type;
constexpr std::int64_t kPacket = sizeof(Packet) / sizeof(float);
// The register tile: kBlock output channels times kWide vectors of output columns, 24
// accumulators where there are 32 vector registers (AVX-512), 8 where there are 16 (AVX2: with
// 4 channels times 3 vectors it measured slower).
constexpr std::int64_t kBlock = 8;
constexpr int kWide = EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32 ? 3 : 1;
constexpr std::int64_t kBandBytes = 256 * 1024;     // a band's padded input rows
constexpr std::int64_t kMinimumTasksPerThread = 4;  // bands, so that the threads stay busy
// The private bands, aligned to the widest vector (Eigen's allocator: 64 bytes with AVX-512), so
// that a band's vectors at multiples of kPacket never straddle a cache line: the weight gradient,
// which reads its gradient band that way, runs 1.6x faster than from std::vector's 16-byte
// alignment (measured, docs/performance.md).
using AlignedFloats = std::vector<float, Eigen::aligned_allocator<float>>;

// Weights repacked as [ceil(O / 8)][C][KH][KW][8], zeros for the missing channels of the last
// block: the 8 weights one tap multiplies are adjacent.
std::vector<float> pack_weights(const ConvGeometry& g, const float* weight) {
  const std::int64_t blocks = (g.column_channels + kBlock - 1) / kBlock, taps = g.patch_size();
  std::vector<float> packed(static_cast<std::size_t>(blocks * taps * kBlock), 0.0f);
  for (std::int64_t o = 0; o < g.column_channels; ++o)
    for (std::int64_t t = 0; t < taps; ++t)
      packed[static_cast<std::size_t>(((o / kBlock) * taps + t) * kBlock + o % kBlock)] =
          weight[o * taps + t];
  return packed;
}

// Where one band reads: its padded rows, `width` floats each (the image's columns shifted by
// the padding, zeros around, and room for the last vector's overhang).
struct PaddedBand {
  std::int64_t rows = 0, width = 0;
  std::int64_t plane() const { return rows * width; }
};

PaddedBand band_layout(const ConvGeometry& g, std::int64_t output_rows) {
  const std::int64_t vectors = (g.column_width + kPacket - 1) / kPacket;
  return {output_rows + g.dilation * (g.kernel_height - 1),
          vectors * kPacket + g.dilation * (g.kernel_width - 1)};
}

std::int64_t rows_per_band(const ConvGeometry& g) {
  const PaddedBand one = band_layout(g, 1);
  const std::int64_t fit =
      kBandBytes / std::max<std::int64_t>(g.image_channels * one.width * 4, 1) - (one.rows - 1);
  const std::int64_t busy =
      (g.batch * g.column_height + kMinimumTasksPerThread * num_threads() - 1) /
      (kMinimumTasksPerThread * num_threads());
  return std::clamp<std::int64_t>(std::min(fit, busy), 1, g.column_height);
}

// Copies image rows [y0 - top, ...) of channels [c_begin, c_end) into the band buffer, each
// shifted right by `left` columns, zeros around (a row's columns past the band's width are never
// read, so they are left out).
void fill_band(const ConvGeometry& g, const float* image, std::int64_t y0, std::int64_t top,
               std::int64_t left, const PaddedBand& b, std::int64_t c_begin, std::int64_t c_end,
               float* band) {
  std::fill(band, band + (c_end - c_begin) * b.plane(), 0.0f);
  const std::int64_t x_begin = std::clamp<std::int64_t>(-left, 0, g.image_width);
  const std::int64_t x_end = std::clamp<std::int64_t>(b.width - left, x_begin, g.image_width);
  for (std::int64_t c = c_begin; c < c_end; ++c)
    for (std::int64_t r = 0; r < b.rows; ++r) {
      const std::int64_t iy = y0 - top + r;
      if (iy < 0 || iy >= g.image_height) continue;
      std::memcpy(band + (c - c_begin) * b.plane() + r * b.width + left + x_begin,
                  image + (c * g.image_height + iy) * g.image_width + x_begin,
                  sizeof(float) * (x_end - x_begin));
    }
}

// One block of output channels at Vectors x kPacket adjacent output columns of one row: `in` is
// the band at that row and column, `w` the block's packed weights; Width is the window's width
// when it is not 0. Writes `channels` (<= kBlock) rows of `columns` values at `out`, `out_plane`
// apart.
template <int Vectors, int Width>
void tile(const ConvGeometry& g, const PaddedBand& b, const float* in, const float* w,
          const float* bias, std::int64_t channels, std::int64_t columns, float* out,
          std::int64_t out_plane) {
  const std::int64_t kernel_width = Width > 0 ? Width : g.kernel_width;
  Packet acc[kBlock][Vectors];
  for (std::int64_t o = 0; o < kBlock; ++o)
    for (int v = 0; v < Vectors; ++v)
      acc[o][v] = Eigen::internal::pset1<Packet>(bias != nullptr && o < channels ? bias[o] : 0.0f);
  for (std::int64_t c = 0; c < g.image_channels; ++c)
    for (std::int64_t i = 0; i < g.kernel_height; ++i) {
      const float* row = in + c * b.plane() + i * g.dilation * b.width;
      for (std::int64_t j = 0; j < kernel_width; ++j, w += kBlock) {
        Packet x[Vectors];
        for (int v = 0; v < Vectors; ++v)
          x[v] = Eigen::internal::ploadu<Packet>(row + j * g.dilation + v * kPacket);
        for (std::int64_t o = 0; o < kBlock; ++o) {
          const Packet weight = Eigen::internal::pset1<Packet>(w[o]);
          for (int v = 0; v < Vectors; ++v)
            acc[o][v] = Eigen::internal::pmadd(weight, x[v], acc[o][v]);
        }
      }
    }
  for (std::int64_t o = 0; o < channels; ++o)
    for (int v = 0; v < Vectors; ++v) {
      const std::int64_t left = columns - v * kPacket;
      if (left >= kPacket) {
        Eigen::internal::pstoreu(out + o * out_plane + v * kPacket, acc[o][v]);
      } else if (left > 0) {
        alignas(64) float lanes[kPacket];
        Eigen::internal::pstoreu(lanes, acc[o][v]);
        std::memcpy(out + o * out_plane + v * kPacket, lanes, sizeof(float) * left);
      }
    }
}

// tile's instances for a window width: 3 and 5 fixed at compile time (their tap loops unrolled:
// 1.3-1.6x faster at 3x3, measured), any other width read from the geometry.
using Tile = void (*)(const ConvGeometry&, const PaddedBand&, const float*, const float*,
                      const float*, std::int64_t, std::int64_t, float*, std::int64_t);
template <int Vectors>
Tile tile_for(std::int64_t kernel_width) {
  if (kernel_width == 3) return tile<Vectors, 3>;
  if (kernel_width == 5) return tile<Vectors, 5>;
  return tile<Vectors, 0>;
}

// Every output of `rows` rows of output channel block k from the band, into `out` (the band's
// first row of output channel 0; channels `out_plane` apart).
void band_rows(const ConvGeometry& g, const PaddedBand& b, const float* band, const float* packed,
               const float* bias, std::int64_t k, std::int64_t rows, float* out,
               std::int64_t out_plane) {
  const std::int64_t channels = std::min(kBlock, g.column_channels - k * kBlock);
  const float* w = packed + k * g.patch_size() * kBlock;
  const float* tile_bias = bias != nullptr ? bias + k * kBlock : nullptr;
  float* tile_out = out + k * kBlock * out_plane;
  const Tile wide = tile_for<kWide>(g.kernel_width), narrow = tile_for<1>(g.kernel_width);
  for (std::int64_t y = 0; y < rows; ++y) {
    const float* in = band + y * b.width;
    float* row_out = tile_out + y * g.column_width;
    std::int64_t x = 0;
    for (; x + kWide * kPacket <= g.column_width; x += kWide * kPacket)
      wide(g, b, in + x, w, tile_bias, channels, kWide * kPacket, row_out + x, out_plane);
    for (; x < g.column_width; x += kPacket)
      narrow(g, b, in + x, w, tile_bias, channels, g.column_width - x, row_out + x, out_plane);
  }
}

// im2col copies each input value once per tap of the window, so the larger the window the more
// the direct kernel saves. Measured (docs/performance.md): from 5x5 on it is faster on both
// instruction sets; at 3x3 it is 1.3-2.1x faster with AVX-512's 3-vector tiles and, with AVX2's
// 1-vector tiles, level with 16-32 channels and 0.8x with 128. So the forward and the input
// gradient take it at 3x3 on AVX-512 only.
constexpr std::int64_t kMinimumTaps = kWide == 3 ? 9 : 25;

// Whether the direct kernel serves a stride-1 forward of this window.
bool direct_window(const ConvGeometry& g, std::int64_t minimum_taps) {
  return g.stride == 1 && g.column_channels >= kBlock &&
         g.kernel_height * g.kernel_width >= minimum_taps;
}

// An undilated stride-1 window of 4 taps or more into fewer output channels than a block (GGCNN's
// and GR-ConvNet3's 2x2 heads, 32 -> 4): im2col's GEMM then has 1-7 rows, and the direct kernel,
// with part of its block idle, is still faster (measured, docs/performance.md, 2026-12-23: the
// 2x2 heads' weight gradient 1.7x on AVX-512 and 1.8x on AVX2, 5x5 16 -> 4 and 11x11 3 -> 4
// 1.9-2.3x on AVX-512; the heads' forward 1.4x on AVX-512 only, AVX2's one-vector tile 0.84x);
// with 1x1 windows it loses (0.5-0.8x). The input gradient's adjoint takes these windows too
// (direct_backward_image_applies).
bool few_outputs_window(const ConvGeometry& g) {
  return g.stride == 1 && g.dilation == 1 && g.column_channels < kBlock &&
         g.kernel_height * g.kernel_width >= 4;
}
}  // namespace

std::int64_t direct_minimum_taps() {
  return kMinimumTaps;
}

bool direct_forward_applies(const ConvGeometry& g) {
  return direct_window(g, kMinimumTaps) || (kWide == 3 && few_outputs_window(g));
}

DirectWindow make_direct_window(const ConvGeometry& g, std::int64_t top, std::int64_t left,
                                const float* weight) {
  return {g, top, left, pack_weights(g, weight)};
}

std::int64_t direct_band_floats(const DirectWindow& w, std::int64_t rows) {
  return w.geometry.image_channels * band_layout(w.geometry, rows).plane();
}

void direct_band(const DirectWindow& w, const float* image, const float* bias, std::int64_t y0,
                 std::int64_t y1, float* band, float* out, std::int64_t out_plane) {
  const ConvGeometry& g = w.geometry;
  const PaddedBand b = band_layout(g, y1 - y0);
  fill_band(g, image, y0, w.top, w.left, b, 0, g.image_channels, band);
  for (std::int64_t k = 0; k * kBlock < g.column_channels; ++k)
    band_rows(g, b, band, w.packed.data(), bias, k, y1 - y0, out, out_plane);
}

void direct_forward(const ConvGeometry& g, const float* image, const float* weight,
                    const float* bias, float* columns) {
  const DirectWindow w = make_direct_window(g, g.padding, g.padding, weight);
  const std::int64_t rows = rows_per_band(g);
  const std::int64_t bands_per_image = (g.column_height + rows - 1) / rows;
#pragma omp parallel num_threads(num_threads())
  {
    AlignedFloats band(static_cast<std::size_t>(direct_band_floats(w, rows)));
#pragma omp for schedule(dynamic)
    for (std::int64_t task = 0; task < g.batch * bands_per_image; ++task) {
      const std::int64_t n = task / bands_per_image;
      const std::int64_t y0 = (task % bands_per_image) * rows;
      const std::int64_t y1 = std::min(y0 + rows, g.column_height);
      direct_band(w, image + n * g.image_size(), bias, y0, y1, band.data(),
                  columns + n * g.column_channels * g.column_plane() + y0 * g.column_width,
                  g.column_plane());
    }
  }
}

namespace {
// The adjoint geometry of a stride-1 convolution with a square window: its input gradient is the
// forward of the output gradient through the same window flipped and transposed, padded by
// dilation x (window - 1) - padding.
ConvGeometry adjoint_geometry(const ConvGeometry& g) {
  ConvGeometry a = g;
  a.image_channels = g.column_channels;
  a.image_height = g.column_height;
  a.image_width = g.column_width;
  a.column_channels = g.image_channels;
  a.column_height = g.image_height;
  a.column_width = g.image_width;
  a.padding = g.dilation * (g.kernel_height - 1) - g.padding;
  return a;
}
}  // namespace

bool direct_backward_image_applies(const ConvGeometry& g) {
  // The adjoint's output is the image only when the image is exactly the size the window reaches
  // (a transposed convolution's output padding makes it larger). For few_outputs_window's
  // windows im2col's GEMM has an inner dimension of 1-7 and the direct adjoint wins (GGCNN's 2x2
  // heads 2.5x on AVX-512, 1.7x on AVX2; 5x5 16 -> 4 5.3x); 1x1 ones (1.0-1.1x, GGCNN2's heads)
  // are left to im2col.
  return g.stride == 1 && g.kernel_height == g.kernel_width &&
         g.padding <= g.dilation * (g.kernel_height - 1) &&
         g.column_height == g.image_height + 2 * g.padding - g.dilation * (g.kernel_height - 1) &&
         g.column_width == g.image_width + 2 * g.padding - g.dilation * (g.kernel_width - 1) &&
         (direct_window(adjoint_geometry(g), kMinimumTaps) ||
          (few_outputs_window(g) && direct_window(adjoint_geometry(g), 1)));
}

void direct_backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                           float* image_grad) {
  const ConvGeometry a = adjoint_geometry(g);
  // adjoint weight [C][O][KH][KW]: weight[o][c][KH - 1 - i][KW - 1 - j].
  const std::int64_t K = g.kernel_height, taps = K * K;
  std::vector<float> flipped(static_cast<std::size_t>(g.image_channels * g.column_channels * taps));
  for (std::int64_t o = 0; o < g.column_channels; ++o)
    for (std::int64_t c = 0; c < g.image_channels; ++c)
      for (std::int64_t t = 0; t < taps; ++t)
        flipped[static_cast<std::size_t>((c * g.column_channels + o) * taps + (taps - 1 - t))] =
            weight[(o * g.image_channels + c) * taps + t];
  direct_forward(a, column_grad, flipped.data(), nullptr, image_grad);
}

namespace {
// The weight gradient's register tile: kWeightOutputs output channels times 3 adjacent taps of
// one window row, 24 accumulators where there are 32 vector registers, 12 where there are 16 (a
// block of 8 channels in two halves; 8 channels times 1 tap measured slower).
constexpr std::int64_t kWeightOutputs = EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32 ? 8 : 4;
constexpr int kWeightTaps = 3;
constexpr std::int64_t kChannelsPerTask = 8;  // input channels per task: one gradient copy each
constexpr std::int64_t kGradientBandBytes = 512 * 1024;  // a band of 8 channels' gradient rows

// Rows [y0, y1) of output channels [k kBlock, k kBlock + kBlock) of one image's column gradient
// as [kBlock][y1 - y0][width], zeros past the columns and for the channels past the last.
void fill_gradient_band(const ConvGeometry& g, const float* column_grad, std::int64_t k,
                        std::int64_t y0, std::int64_t y1, std::int64_t width, float* band) {
  const std::int64_t channels = std::min(kBlock, g.column_channels - k * kBlock);
  std::fill(band, band + kBlock * (y1 - y0) * width, 0.0f);
  for (std::int64_t o = 0; o < channels; ++o)
    for (std::int64_t y = y0; y < y1; ++y)
      std::memcpy(band + (o * (y1 - y0) + y - y0) * width,
                  column_grad + ((k * kBlock + o) * g.column_height + y) * g.column_width,
                  sizeof(float) * g.column_width);
}

// Adds to taps (i, j0 .. j0 + Taps - 1) of `channels` (<= kWeightOutputs) output channels'
// weights for one input channel (`dw` the first's, `dw_channel_stride` apart) the products of
// their gradient band of `rows` rows (`grad`, `rows` x `width` apart) with the padded input band
// `in` that they read, summed in vector registers.
template <int Taps>
void weight_tile(const ConvGeometry& g, const PaddedBand& b, const float* in, const float* grad,
                 std::int64_t rows, std::int64_t width, std::int64_t i, std::int64_t j0,
                 std::int64_t channels, float* dw, std::int64_t dw_channel_stride) {
  Packet acc[kWeightOutputs][Taps];
  for (std::int64_t o = 0; o < kWeightOutputs; ++o)
    for (int t = 0; t < Taps; ++t) acc[o][t] = Eigen::internal::pset1<Packet>(0.0f);
  const std::int64_t plane = rows * width;
  for (std::int64_t y = 0; y < rows; ++y) {
    const float* row = in + (y + i * g.dilation) * b.width + j0 * g.dilation;
    const float* grad_row = grad + y * width;
    for (std::int64_t x = 0; x < width; x += kPacket) {
      Packet v[Taps];
      for (int t = 0; t < Taps; ++t)
        v[t] = Eigen::internal::ploadu<Packet>(row + x + t * g.dilation);
      for (std::int64_t o = 0; o < kWeightOutputs; ++o) {
        const Packet gv = Eigen::internal::pload<Packet>(grad_row + o * plane + x);
        for (int t = 0; t < Taps; ++t) acc[o][t] = Eigen::internal::pmadd(gv, v[t], acc[o][t]);
      }
    }
  }
  for (std::int64_t o = 0; o < channels; ++o)
    for (int t = 0; t < Taps; ++t)
      dw[o * dw_channel_stride + i * g.kernel_width + j0 + t] += Eigen::internal::predux(acc[o][t]);
}

// weight_tile for 1, 2 and 3 taps: entry n - 1 sums n adjacent taps of a window row.
using WeightTile = void (*)(const ConvGeometry&, const PaddedBand&, const float*, const float*,
                            std::int64_t, std::int64_t, std::int64_t, std::int64_t, std::int64_t,
                            float*, std::int64_t);
constexpr WeightTile kWeightTiles[] = {weight_tile<1>, weight_tile<2>, weight_tile<3>};
}  // namespace

// Measured (docs/performance.md, 2026-12-23): faster than im2col's from 5x5 on (1.2-1.6x) and at
// 3x3 with up to 32 image channels (1.2-1.4x); slower at 3x3 with 128 image channels, where
// im2col's GEMM has a deep inner dimension, and at 1x1. Dilated windows with AVX-512's tile only
// (1.1-1.2x; AVX2's 0.9x). And the few-output windows of few_outputs_window.
bool direct_backward_weight_applies(const ConvGeometry& g) {
  const std::int64_t taps = g.kernel_height * g.kernel_width;
  return (direct_window(g, 9) && (taps >= 25 || g.image_channels <= 32) &&
          (g.dilation == 1 || kWeightOutputs == 8)) ||
         few_outputs_window(g);
}

void direct_add_weight_gradient(const ConvGeometry& g, const float* image, const float* column_grad,
                                float* weight_grad) {
  const std::int64_t width = (g.column_width + kPacket - 1) / kPacket * kPacket;
  const std::int64_t rows =
      std::clamp<std::int64_t>(kGradientBandBytes / (kBlock * width * 4), 1, g.column_height);
  const PaddedBand full = band_layout(g, rows);
  const std::int64_t blocks = (g.column_channels + kBlock - 1) / kBlock;
  const std::int64_t groups = (g.image_channels + kChannelsPerTask - 1) / kChannelsPerTask;
  const std::int64_t taps = g.kernel_height * g.kernel_width, stride = g.image_channels * taps;
#pragma omp parallel num_threads(num_threads())
  {
    AlignedFloats grad(static_cast<std::size_t>(kBlock * rows * width));
    AlignedFloats in(static_cast<std::size_t>(full.plane()));
#pragma omp for schedule(dynamic)
    for (std::int64_t task = 0; task < blocks * groups; ++task) {
      const std::int64_t k = task / groups, c_begin = (task % groups) * kChannelsPerTask;
      const std::int64_t c_end = std::min(c_begin + kChannelsPerTask, g.image_channels);
      const std::int64_t channels = std::min(kBlock, g.column_channels - k * kBlock);
      for (std::int64_t y0 = 0; y0 < g.column_height; y0 += rows) {
        const std::int64_t y1 = std::min(y0 + rows, g.column_height);
        const PaddedBand b = band_layout(g, y1 - y0);
        fill_gradient_band(g, column_grad, k, y0, y1, width, grad.data());
        for (std::int64_t c = c_begin; c < c_end; ++c) {
          fill_band(g, image, y0, g.padding, g.padding, b, c, c + 1, in.data());
          float* dw = weight_grad + (k * kBlock * g.image_channels + c) * taps;
          for (std::int64_t o = 0; o < channels; o += kWeightOutputs)
            for (std::int64_t i = 0; i < g.kernel_height; ++i)
              for (std::int64_t j0 = 0; j0 < g.kernel_width;) {
                const std::int64_t n = std::min<std::int64_t>(kWeightTaps, g.kernel_width - j0);
                kWeightTiles[n - 1](g, b, in.data(), grad.data() + o * (y1 - y0) * width, y1 - y0,
                                    width, i, j0, std::min(kWeightOutputs, channels - o),
                                    dw + o * stride, stride);
                j0 += n;
              }
        }
      }
    }
  }
}

void direct_backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                            float* weight_grad) {
  std::fill(weight_grad, weight_grad + g.column_channels * g.patch_size(), 0.0f);
  ConvGeometry one = g;
  one.batch = 1;
  for (std::int64_t n = 0; n < g.batch; ++n)
    direct_add_weight_gradient(one, image + n * g.image_size(),
                               column_grad + n * g.column_channels * g.column_plane(), weight_grad);
}

}  // namespace vqgrasp::kernels
