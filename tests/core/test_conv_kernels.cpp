// The fast convolution kernels against the naive references on random geometries, with one
// thread and with several, batches smaller and larger than the thread count; and the same bits
// whatever the thread count or the team OpenMP really gives.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "core/conv_kernels.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::kernels {
namespace {
std::vector<float> random_vector(std::int64_t n, Generator& gen) {
  std::vector<float> v(static_cast<std::size_t>(n));
  for (float& x : v) x = gen.uniform(-1.0f, 1.0f);
  return v;
}

void expect_close(const std::vector<float>& fast, const std::vector<float>& naive,
                  const char* what) {
  ASSERT_EQ(fast.size(), naive.size());
  for (std::size_t i = 0; i < fast.size(); ++i)
    ASSERT_NEAR(fast[i], naive[i], 1e-4f + 1e-4f * std::fabs(naive[i])) << what << " element " << i;
}

ConvGeometry random_geometry(Generator& gen) {
  ConvGeometry g;
  g.batch = 1 + static_cast<std::int64_t>(gen.uniform_int(4));
  g.image_channels = 1 + static_cast<std::int64_t>(gen.uniform_int(5));
  g.column_channels = 1 + static_cast<std::int64_t>(gen.uniform_int(6));
  g.kernel_height = 1 + static_cast<std::int64_t>(gen.uniform_int(6));
  g.kernel_width = 1 + static_cast<std::int64_t>(gen.uniform_int(6));
  g.stride = 1 + static_cast<std::int64_t>(gen.uniform_int(3));
  g.dilation = 1 + static_cast<std::int64_t>(gen.uniform_int(3));
  g.padding = static_cast<std::int64_t>(gen.uniform_int(4));
  g.image_height = 6 + static_cast<std::int64_t>(gen.uniform_int(30));
  g.image_width = 6 + static_cast<std::int64_t>(gen.uniform_int(30));
  const auto out = [&](std::int64_t size, std::int64_t k) {
    return (size + 2 * g.padding - g.dilation * (k - 1) - 1) / g.stride + 1;
  };
  g.column_height = out(g.image_height, g.kernel_height);
  g.column_width = out(g.image_width, g.kernel_width);
  return g;
}

// The three fast kernels' outputs, concatenated, on data drawn from `gen`.
std::vector<float> fast_outputs(const ConvGeometry& g, std::uint64_t seed) {
  Generator gen(seed);
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> columns(column_grad.size()), image_grad(image.size()),
      weight_grad(weight.size());
  forward(g, image.data(), weight.data(), nullptr, columns.data());
  backward_image(g, column_grad.data(), weight.data(), image_grad.data());
  backward_weight(g, image.data(), column_grad.data(), weight_grad.data());
  std::vector<float> all = columns;
  all.insert(all.end(), image_grad.begin(), image_grad.end());
  all.insert(all.end(), weight_grad.begin(), weight_grad.end());
  return all;
}

// 11x11 over a 3-channel 120x120 image into 4 channels: the column buffer holds a few rows, so
// there are several tiles per image.
ConvGeometry tiled_geometry(std::int64_t batch) {
  ConvGeometry g;
  g.batch = batch;
  g.image_channels = 3;
  g.image_height = g.image_width = 120;
  g.column_channels = 4;
  g.kernel_height = g.kernel_width = 11;
  g.padding = 5;
  g.column_height = g.column_width = 120;
  return g;
}

// GGCNN's last transposed convolution, smaller: 9x9 windows at stride 3 between a 16-channel
// 120x120 image and 16 channels of 40x40, so the phase-split backward_image has several tasks
// per phase (and the forward and weight gradient are split by phase too).
ConvGeometry strided_geometry(std::int64_t batch) {
  ConvGeometry g;
  g.batch = batch;
  g.image_channels = 16;
  g.image_height = g.image_width = 120;
  g.column_channels = 16;
  g.kernel_height = g.kernel_width = 9;
  g.stride = 3;
  g.padding = 3;
  g.column_height = g.column_width = 40;
  return g;
}

// Batch 1 and 3 (fewer images than lanes) and 6; 12 output channels, which the direct forward
// takes (a full block of 8 and a part block of 4); 5x5 between 8 and 16 channels, whose input
// gradient is direct too; and a strided one.
std::vector<ConvGeometry> tiled_geometries() {
  ConvGeometry direct = tiled_geometry(2);
  direct.column_channels = 12;
  ConvGeometry both_direct = tiled_geometry(2);
  both_direct.image_channels = 8;
  both_direct.column_channels = 16;
  both_direct.kernel_height = both_direct.kernel_width = 5;
  both_direct.padding = 2;
  return {tiled_geometry(1), tiled_geometry(3),  tiled_geometry(6), direct,
          both_direct,       strided_geometry(2)};
}

// A stride-1 geometry the direct kernel serves (the forward from 25 taps, the input gradient's
// adjoint from 9 on AVX-512): 8 to 20 output channels, windows 3 to 7 high and 1 to 8 wide (the
// widths of 3 and 5 it unrolls among them) of 9 taps or more, widths from under one vector to
// several blocks of three vectors.
ConvGeometry random_direct_geometry(Generator& gen) {
  ConvGeometry g;
  do {
    g = random_geometry(gen);
    g.stride = 1;
    g.column_channels = 8 + static_cast<std::int64_t>(gen.uniform_int(13));
    g.kernel_height = 3 + static_cast<std::int64_t>(gen.uniform_int(5));
    g.kernel_width = 1 + static_cast<std::int64_t>(gen.uniform_int(8));
    g.image_width = 1 + static_cast<std::int64_t>(gen.uniform_int(110));
    g.column_height = g.image_height + 2 * g.padding - g.dilation * (g.kernel_height - 1);
    g.column_width = g.image_width + 2 * g.padding - g.dilation * (g.kernel_width - 1);
  } while (g.column_height < 1 || g.column_width < 1 || g.kernel_height * g.kernel_width < 9);
  return g;
}
// A random geometry with stride 2 to 4, dilation 1, windows 1 to 9 (smaller and larger than the
// stride) and paddings up to the window; its output may be empty (the caller skips it).
ConvGeometry random_strided_geometry(Generator& gen) {
  ConvGeometry g = random_geometry(gen);
  g.stride = 2 + static_cast<std::int64_t>(gen.uniform_int(3));
  g.dilation = 1;
  g.kernel_height = 1 + static_cast<std::int64_t>(gen.uniform_int(9));
  g.kernel_width = 1 + static_cast<std::int64_t>(gen.uniform_int(9));
  g.padding = static_cast<std::int64_t>(
      gen.uniform_int(static_cast<std::uint64_t>(std::min(g.kernel_height, g.kernel_width))));
  const auto out = [&](std::int64_t size, std::int64_t k) {
    return (size + 2 * g.padding - (k - 1) - 1) / g.stride + 1;
  };
  g.column_height = out(g.image_height, g.kernel_height);
  g.column_width = out(g.image_width, g.kernel_width);
  return g;
}

using ForwardKernel = void (*)(const ConvGeometry&, const float*, const float*, const float*,
                               float*);

// `kernel` against the naive forward on random data for `g`, with and without bias, at 1 and 3
// threads.
void expect_forward_matches_naive(const ConvGeometry& g, Generator& gen, ForwardKernel kernel,
                                  const std::string& what) {
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto bias = random_vector(g.column_channels, gen);
  std::vector<float> naive(
      static_cast<std::size_t>(g.batch * g.column_channels * g.column_plane()));
  for (const float* b : {bias.data(), static_cast<const float*>(nullptr)}) {
    reference::forward(g, image.data(), weight.data(), b, naive.data());
    for (int threads : {1, 3}) {
      set_num_threads(threads);
      std::vector<float> fast(naive.size(), -7.0f);
      kernel(g, image.data(), weight.data(), b, fast.data());
      SCOPED_TRACE(what + ": stride " + std::to_string(g.stride) + ", window " +
                   std::to_string(g.kernel_height) + "x" + std::to_string(g.kernel_width) +
                   ", padding " + std::to_string(g.padding) + ", " +
                   std::to_string(g.column_channels) + " channels, width " +
                   std::to_string(g.column_width) + ", " + std::to_string(threads) + " threads");
      expect_close(fast, naive, b != nullptr ? "forward with bias" : "forward");
    }
  }
}
using ImageKernel = void (*)(const ConvGeometry&, const float*, const float*, float*);

// `kernel` against the naive backward_image on random data for `g`, at 1 and 3 threads.
void expect_backward_image_matches_naive(const ConvGeometry& g, Generator& gen,
                                         ImageKernel kernel) {
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> naive(static_cast<std::size_t>(g.batch * g.image_size()));
  reference::backward_image(g, column_grad.data(), weight.data(), naive.data());
  for (int threads : {1, 3}) {
    set_num_threads(threads);
    std::vector<float> fast(naive.size(), -7.0f);
    kernel(g, column_grad.data(), weight.data(), fast.data());
    SCOPED_TRACE("stride " + std::to_string(g.stride) + ", window " +
                 std::to_string(g.kernel_height) + "x" + std::to_string(g.kernel_width) +
                 ", dilation " + std::to_string(g.dilation) + ", padding " +
                 std::to_string(g.padding) + ", " + std::to_string(threads) + " threads");
    expect_close(fast, naive, "backward_image");
  }
}

using WeightKernel = void (*)(const ConvGeometry&, const float*, const float*, float*);

// `kernel` against the naive backward_weight on random data for `g`, at 1 and 3 threads.
void expect_backward_weight_matches_naive(const ConvGeometry& g, Generator& gen,
                                          WeightKernel kernel, const std::string& what) {
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> naive(static_cast<std::size_t>(g.column_channels * g.patch_size()));
  reference::backward_weight(g, image.data(), column_grad.data(), naive.data());
  for (int threads : {1, 3}) {
    set_num_threads(threads);
    std::vector<float> fast(naive.size(), -7.0f);
    kernel(g, image.data(), column_grad.data(), fast.data());
    SCOPED_TRACE(what + ": stride " + std::to_string(g.stride) + ", window " +
                 std::to_string(g.kernel_height) + "x" + std::to_string(g.kernel_width) +
                 ", dilation " + std::to_string(g.dilation) + ", padding " +
                 std::to_string(g.padding) + ", " + std::to_string(g.column_channels) +
                 " output channels, " + std::to_string(threads) + " threads");
    expect_close(fast, naive, "backward_weight");
  }
}
}  // namespace

TEST(ConvKernels, SameBitsWhateverTheThreadCount) {
  for (const ConvGeometry& g : tiled_geometries()) {
    set_num_threads(1);
    const std::vector<float> one = fast_outputs(g, 21);
    for (int threads : {2, 3, 5}) {
      set_num_threads(threads);
      EXPECT_EQ(fast_outputs(g, 21), one) << "batch " << g.batch << ", " << threads << " threads";
    }
  }
  set_num_threads(0);
}

TEST(ConvKernels, ATeamSmallerThanTheThreadCountIsFine) {
  // Called from inside another parallel region with nesting off, each call's team has one
  // thread although num_threads() asks for four: no buffer may be indexed by thread number.
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
  for (const ConvGeometry& g : tiled_geometries()) {
    set_num_threads(1);
    const std::vector<float> one = fast_outputs(g, 22);
    set_num_threads(4);
    std::vector<std::vector<float>> inner(2);
#pragma omp parallel for num_threads(2)
    for (int k = 0; k < 2; ++k) inner[static_cast<std::size_t>(k)] = fast_outputs(g, 22);
    EXPECT_EQ(inner[0], one) << "batch " << g.batch;
    EXPECT_EQ(inner[1], one) << "batch " << g.batch;
  }
  omp_set_max_active_levels(levels);
  set_num_threads(0);
}

TEST(ConvKernels, FastMatchesNaiveOnRandomGeometries) {
  Generator gen(11);
  int tested = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const ConvGeometry g = random_geometry(gen);
    if (g.column_height < 1 || g.column_width < 1) continue;
    ++tested;
    const auto image = random_vector(g.batch * g.image_size(), gen);
    const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
    const auto bias = random_vector(g.column_channels, gen);
    const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
    for (int threads : {1, 3}) {
      set_num_threads(threads);
      std::vector<float> fast(column_grad.size()), naive(column_grad.size());
      forward(g, image.data(), weight.data(), bias.data(), fast.data());
      reference::forward(g, image.data(), weight.data(), bias.data(), naive.data());
      expect_close(fast, naive, "forward");
      std::vector<float> fast_image(image.size()), naive_image(image.size());
      backward_image(g, column_grad.data(), weight.data(), fast_image.data());
      reference::backward_image(g, column_grad.data(), weight.data(), naive_image.data());
      expect_close(fast_image, naive_image, "backward_image");
      std::vector<float> fast_weight(weight.size()), naive_weight(weight.size());
      backward_weight(g, image.data(), column_grad.data(), fast_weight.data());
      reference::backward_weight(g, image.data(), column_grad.data(), naive_weight.data());
      expect_close(fast_weight, naive_weight, "backward_weight");
    }
  }
  set_num_threads(0);
  EXPECT_GT(tested, 40);
}

TEST(ConvKernels, DirectForwardMatchesNaiveOnRandomGeometries) {
  Generator gen(13);
  for (int trial = 0; trial < 40; ++trial) {
    const ConvGeometry g = random_direct_geometry(gen);
    ASSERT_EQ(direct_forward_applies(g), g.kernel_height * g.kernel_width >= direct_minimum_taps());
    expect_forward_matches_naive(g, gen, direct_forward, "trial " + std::to_string(trial));
  }
  set_num_threads(0);
}

TEST(ConvKernels, DirectForwardTakesStrideOneWithEightChannelsAndAWideWindow) {
  ConvGeometry g = tiled_geometry(1);
  // 4 output channels: the direct kernel with AVX-512's wide tiles, im2col's GEMM with AVX2's.
  EXPECT_EQ(direct_forward_applies(g), EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32);
  g.column_channels = 8;
  EXPECT_TRUE(direct_forward_applies(g));
  g.kernel_height = g.kernel_width = 3;  // with AVX-512's 32 vector registers only
  EXPECT_EQ(direct_forward_applies(g), EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32);
  g.kernel_height = g.kernel_width = 1;
  EXPECT_FALSE(direct_forward_applies(g));
  g.kernel_height = g.kernel_width = 5;
  EXPECT_TRUE(direct_forward_applies(g));
  g.stride = 2;
  EXPECT_FALSE(direct_forward_applies(g));
}

// The phase-split backward_image against the naive one: strides 2 to 4, windows smaller than the
// stride (phases without taps), paddings up to the window, image sizes that leave rows and
// columns no tap reaches (a transposed convolution's output padding).
TEST(ConvKernels, PhaseBackwardImageMatchesNaiveOnRandomGeometries) {
  Generator gen(14);
  int tested = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const ConvGeometry g = random_strided_geometry(gen);
    if (g.column_height < 1 || g.column_width < 1) continue;
    ++tested;
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_backward_image_matches_naive(g, gen, phase_backward_image);
  }
  set_num_threads(0);
  EXPECT_GT(tested, 60);
  ConvGeometry g = strided_geometry(1);
  EXPECT_TRUE(phase_backward_image_applies(g));
  g.image_channels = 3;
  EXPECT_FALSE(phase_backward_image_applies(g));
  g.image_channels = 8;
  g.dilation = 2;
  EXPECT_FALSE(phase_backward_image_applies(g));
  g.dilation = 1;
  g.stride = 1;
  EXPECT_FALSE(phase_backward_image_applies(g));
}

// The phases summed by the direct kernel against the naive backward_image: the random strided
// geometries above with 1 to 20 image channels (the direct kernel's output channels: part blocks,
// one and two blocks of 8) and 1 to 12 column channels, and images up to 160 wide, so that a
// phase's rows span AVX-512's three-vector tiles and the one-vector ones after them.
TEST(ConvKernels, PhaseDirectBackwardImageMatchesNaiveOnRandomGeometries) {
  Generator gen(21);
  int tested = 0;
  for (int trial = 0; trial < 80; ++trial) {
    ConvGeometry g = random_strided_geometry(gen);
    g.image_channels = 1 + static_cast<std::int64_t>(gen.uniform_int(20));
    g.column_channels = 1 + static_cast<std::int64_t>(gen.uniform_int(12));
    if (trial % 4 == 0) {
      g.image_width = 100 + static_cast<std::int64_t>(gen.uniform_int(60));
      g.column_width = (g.image_width + 2 * g.padding - g.kernel_width) / g.stride + 1;
    }
    if (g.column_height < 1 || g.column_width < 1) continue;
    ++tested;
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_backward_image_matches_naive(g, gen, phase_direct_backward_image);
  }
  set_num_threads(0);
  EXPECT_GT(tested, 60);
  // Taken with AVX-512's 32 vector registers only.
  const bool wide_tiles = EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32;
  ConvGeometry g = strided_geometry(1);
  EXPECT_EQ(phase_direct_backward_image_applies(g), wide_tiles);
  g.column_channels = 64;  // the VQ-VAE decoder's: the gathered GEMM
  EXPECT_FALSE(phase_direct_backward_image_applies(g));
  EXPECT_TRUE(phase_backward_image_applies(g));
  g.column_channels = 16;
  g.kernel_height = g.kernel_width = 4;  // 1 to 4 taps a phase: the gathered GEMM
  EXPECT_FALSE(phase_direct_backward_image_applies(g));
  g.kernel_height = g.kernel_width = 5;
  EXPECT_EQ(phase_direct_backward_image_applies(g), wide_tiles);
  g.image_channels = 3;
  EXPECT_FALSE(phase_direct_backward_image_applies(g));
}

// The phase-split forward and weight gradient of strided windows against the naive ones: strides 2
// to 4, windows smaller and larger than the stride, every padding up to the window, 8 to 20 output
// channels (a full block of 8 and a part block), with and without bias, at 1 and 3 threads.
TEST(ConvKernels, PhaseForwardMatchesNaiveOnRandomGeometries) {
  Generator gen(17);
  int tested = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ConvGeometry g = random_strided_geometry(gen);
    g.column_channels = 8 + static_cast<std::int64_t>(gen.uniform_int(13));
    if (g.column_height < 1 || g.column_width < 1) continue;
    ++tested;
    expect_forward_matches_naive(g, gen, phase_forward, "trial " + std::to_string(trial));
    expect_backward_weight_matches_naive(g, gen, phase_backward_weight,
                                         "trial " + std::to_string(trial));
  }
  set_num_threads(0);
  EXPECT_GT(tested, 45);
  ConvGeometry g = strided_geometry(1);  // 9x9 at stride 3, 16 image and output channels
  EXPECT_TRUE(phase_forward_applies(g));
  EXPECT_TRUE(phase_backward_weight_applies(g));
  g.image_channels = 8;
  EXPECT_TRUE(phase_forward_applies(g));
  EXPECT_FALSE(phase_backward_weight_applies(g));
  g.image_channels = 16;
  g.kernel_height = g.kernel_width = 10;  // the stride does not divide the window
  EXPECT_TRUE(phase_forward_applies(g));
  EXPECT_FALSE(phase_backward_weight_applies(g));
  g.kernel_height = g.kernel_width = 4;  // 16 taps
  EXPECT_FALSE(phase_forward_applies(g));
  g.kernel_height = g.kernel_width = 9;
  g.column_channels = 4;
  EXPECT_FALSE(phase_forward_applies(g));
  g.column_channels = 16;
  g.dilation = 2;
  EXPECT_FALSE(phase_forward_applies(g));
  g.dilation = 1;
  g.stride = 1;
  EXPECT_FALSE(phase_forward_applies(g));
}

// The direct weight gradient of stride-1 convolutions against the naive one: windows 1 to 9
// wide (every split into tiles of 3, 2 and 1 taps), dilations 1 to 3, paddings up to the
// window's reach, 8 to 20 output channels, widths under one vector to several.
TEST(ConvKernels, DirectBackwardWeightMatchesNaiveOnRandomGeometries) {
  Generator gen(18);
  int tested = 0;
  for (int trial = 0; trial < 50; ++trial) {
    ConvGeometry g = random_geometry(gen);
    g.stride = 1;
    g.column_channels = 8 + static_cast<std::int64_t>(gen.uniform_int(13));
    g.kernel_width = 1 + static_cast<std::int64_t>(gen.uniform_int(9));
    g.image_width = 1 + static_cast<std::int64_t>(gen.uniform_int(60));
    g.column_height = g.image_height + 2 * g.padding - g.dilation * (g.kernel_height - 1);
    g.column_width = g.image_width + 2 * g.padding - g.dilation * (g.kernel_width - 1);
    if (g.column_height < 1 || g.column_width < 1) continue;
    ++tested;
    expect_backward_weight_matches_naive(g, gen, direct_backward_weight,
                                         "trial " + std::to_string(trial));
  }
  // 120 rows of 128 columns: the gradient is summed over several bands of rows.
  ConvGeometry banded = tiled_geometry(2);
  banded.column_channels = 12;
  expect_backward_weight_matches_naive(banded, gen, direct_backward_weight, "several bands");
  set_num_threads(0);
  EXPECT_GT(tested, 35);
  ConvGeometry g = tiled_geometry(1);
  EXPECT_TRUE(direct_backward_weight_applies(g));  // 4 output channels (few_outputs_window)
  g.column_channels = 8;
  EXPECT_TRUE(direct_backward_weight_applies(g));
  g.dilation = 2;  // with AVX-512's 32 vector registers only
  EXPECT_EQ(direct_backward_weight_applies(g), EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32);
  g.dilation = 1;
  g.kernel_height = g.kernel_width = 3;  // with few image channels, not with many
  EXPECT_TRUE(direct_backward_weight_applies(g));
  g.image_channels = 128;
  EXPECT_FALSE(direct_backward_weight_applies(g));
  g.kernel_height = g.kernel_width = 5;
  EXPECT_TRUE(direct_backward_weight_applies(g));
  g.kernel_height = g.kernel_width = 1;
  EXPECT_FALSE(direct_backward_weight_applies(g));
  g.kernel_height = g.kernel_width = 11;
  g.stride = 2;
  EXPECT_FALSE(direct_backward_weight_applies(g));
}

// The direct input gradient of stride-1 convolutions against the naive one: square windows of
// 3 to 7 (5 to 7 where it does not take 3x3 ones), dilated up to 3, paddings from 0
// to the window's reach, 8 to 20 image channels.
TEST(ConvKernels, DirectBackwardImageMatchesNaiveOnRandomGeometries) {
  Generator gen(16);
  const std::int64_t smallest = direct_minimum_taps() <= 9 ? 3 : 5;
  int tested = 0;
  for (int trial = 0; trial < 40; ++trial) {
    ConvGeometry g = random_geometry(gen);
    g.stride = 1;
    g.image_channels = 8 + static_cast<std::int64_t>(gen.uniform_int(13));
    g.kernel_height = g.kernel_width =
        smallest +
        static_cast<std::int64_t>(gen.uniform_int(static_cast<std::uint64_t>(8 - smallest)));
    g.padding = static_cast<std::int64_t>(
        gen.uniform_int(static_cast<std::uint64_t>(g.dilation * (g.kernel_height - 1) + 1)));
    g.column_height = g.image_height + 2 * g.padding - g.dilation * (g.kernel_height - 1);
    g.column_width = g.image_width + 2 * g.padding - g.dilation * (g.kernel_width - 1);
    if (g.column_height < 1 || g.column_width < 1) continue;
    ASSERT_TRUE(direct_backward_image_applies(g));
    ++tested;
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_backward_image_matches_naive(g, gen, direct_backward_image);
  }
  set_num_threads(0);
  EXPECT_GT(tested, 30);
  ConvGeometry g = tiled_geometry(1);  // 3 image channels: too few for the direct forward
  EXPECT_FALSE(direct_backward_image_applies(g));
  g.image_channels = 8;
  EXPECT_TRUE(direct_backward_image_applies(g));
  g.image_height += 1;  // an image larger than the window's reach (output padding)
  EXPECT_FALSE(direct_backward_image_applies(g));
  g.image_height -= 1;
  g.kernel_width = 9;  // not square
  g.column_width = g.image_width + 2 * g.padding - (g.kernel_width - 1);
  EXPECT_FALSE(direct_backward_image_applies(g));
  // 3x3 "same" from a block of column channels: taken with AVX-512's 32 vector registers, not
  // with AVX2's 16 (from fewer, by both: FewOutputChannelsByTheDirectKernel).
  EXPECT_EQ(direct_minimum_taps(), EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32 ? 9 : 25);
  g.column_channels = 8;
  g.kernel_height = g.kernel_width = 3;
  g.padding = 1;
  g.column_height = g.image_height;
  g.column_width = g.image_width;
  EXPECT_EQ(direct_backward_image_applies(g), direct_minimum_taps() == 9);
}

// Stride-1 windows into 1 to 7 output channels (less than one block of the direct kernel), 1x1 to
// 4x4 among them GGCNN's 2x2 heads: the direct forward, weight gradient and input gradient against
// the naive ones, at 1 and 3 threads; and which of them each kernel takes (the forward on AVX-512
// only).
TEST(ConvKernels, FewOutputChannelsByTheDirectKernel) {
  Generator gen(23);
  int tested = 0;
  for (int trial = 0; trial < 40; ++trial) {
    ConvGeometry g = random_geometry(gen);
    g.stride = 1;
    g.dilation = 1;
    g.column_channels = 1 + static_cast<std::int64_t>(gen.uniform_int(7));
    g.image_channels = 8 + static_cast<std::int64_t>(gen.uniform_int(17));
    g.kernel_height = g.kernel_width = 1 + static_cast<std::int64_t>(gen.uniform_int(4));
    g.padding =
        static_cast<std::int64_t>(gen.uniform_int(static_cast<std::uint64_t>(g.kernel_height)));
    g.image_width = 1 + static_cast<std::int64_t>(gen.uniform_int(110));
    g.column_height = g.image_height + 2 * g.padding - (g.kernel_height - 1);
    g.column_width = g.image_width + 2 * g.padding - (g.kernel_width - 1);
    if (g.column_height < 1 || g.column_width < 1) continue;
    ++tested;
    const std::string what = "trial " + std::to_string(trial);
    SCOPED_TRACE(what);
    EXPECT_EQ(direct_forward_applies(g),
              g.kernel_height >= 2 && EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32);
    EXPECT_EQ(direct_backward_weight_applies(g), g.kernel_height >= 2);
    EXPECT_EQ(direct_backward_image_applies(g), g.kernel_height >= 2);
    expect_forward_matches_naive(g, gen, direct_forward, what);
    expect_backward_weight_matches_naive(g, gen, direct_backward_weight, what);
    expect_backward_image_matches_naive(g, gen, direct_backward_image);
  }
  set_num_threads(0);
  EXPECT_GT(tested, 30);
  // GGCNN's four 2x2 heads as one convolution, 32 -> 4 channels from its 301 x 301 maps.
  ConvGeometry heads;
  heads.image_channels = 32;
  heads.column_channels = 4;
  heads.kernel_height = heads.kernel_width = 2;
  heads.image_height = heads.image_width = 301;
  heads.column_height = heads.column_width = 300;
  EXPECT_EQ(direct_forward_applies(heads), EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32);
  EXPECT_TRUE(direct_backward_weight_applies(heads));
  EXPECT_TRUE(direct_backward_image_applies(heads));
  heads.dilation = 2;
  heads.column_height = heads.column_width = 299;
  EXPECT_FALSE(direct_forward_applies(heads));
  EXPECT_FALSE(direct_backward_weight_applies(heads));
}

TEST(ConvKernels, StridedGeometryMatchesNaive) {
  Generator gen(15);
  const ConvGeometry g = strided_geometry(3);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> fast(static_cast<std::size_t>(g.batch * g.image_size())), naive(fast.size());
  backward_image(g, column_grad.data(), weight.data(), fast.data());
  reference::backward_image(g, column_grad.data(), weight.data(), naive.data());
  expect_close(fast, naive, "backward_image");
  const auto image = random_vector(g.batch * g.image_size(), gen);
  std::vector<float> fast_columns(column_grad.size()), naive_columns(column_grad.size());
  forward(g, image.data(), weight.data(), nullptr, fast_columns.data());
  reference::forward(g, image.data(), weight.data(), nullptr, naive_columns.data());
  expect_close(fast_columns, naive_columns, "forward");
  expect_backward_weight_matches_naive(g, gen, backward_weight, "strided");
}

TEST(ConvKernels, LargeImageUsesSeveralTiles) {
  // 11x11 over a 3-channel 120x120 image: the column buffer holds a few rows, so tiling, tile
  // edges and the per-thread weight-gradient sums are all exercised.
  Generator gen(12);
  const ConvGeometry g = tiled_geometry(2);
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> fast(column_grad.size()), naive(column_grad.size());
  forward(g, image.data(), weight.data(), nullptr, fast.data());
  reference::forward(g, image.data(), weight.data(), nullptr, naive.data());
  expect_close(fast, naive, "forward");
  std::vector<float> fast_weight(weight.size()), naive_weight(weight.size());
  backward_weight(g, image.data(), column_grad.data(), fast_weight.data());
  reference::backward_weight(g, image.data(), column_grad.data(), naive_weight.data());
  for (std::size_t i = 0; i < fast_weight.size(); ++i)  // sums of 28,800 products
    ASSERT_NEAR(fast_weight[i], naive_weight[i], 2e-3f + 1e-4f * std::fabs(naive_weight[i]));
}

}  // namespace vqgrasp::kernels
