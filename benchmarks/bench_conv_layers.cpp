// Every GGCNN2 convolution shape at batch 8, forward and backward (input and weight gradients),
// in GFLOP/s and as a fraction of the machine's Eigen float matrix-multiply rate, measured first
// in the same run (a 2048^3 product at the same thread count).
//
//   build/bin/bench_conv_layers [--benchmark_min_time=1]   (VQG_THREADS sets the thread count)
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>

#include "core/conv_kernels.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/threads.hpp"

namespace {
using vqgrasp::kernels::ConvGeometry;

double g_matmul_gflops = 0.0;

// Runs `body` for the benchmark's iterations, timing with a steady clock, and reports GFLOP/s and
// the fraction of the matrix-multiply rate. Returns the GFLOP/s.
template <typename Body>
double run_timed(benchmark::State& state, double flops_per_iteration, Body&& body) {
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    body();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const double gflops = flops_per_iteration * 1e-9 * static_cast<double>(state.iterations()) /
                        std::max(seconds, 1e-12);
  state.counters["GFLOP/s"] = gflops;
  if (g_matmul_gflops > 0) state.counters["of_matmul"] = gflops / g_matmul_gflops;
  return gflops;
}

void BM_EigenMatmul2048(benchmark::State& state) {
  const int n = 2048;
  Eigen::setNbThreads(vqgrasp::num_threads());
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  g_matmul_gflops = 0.0;
  g_matmul_gflops = run_timed(state, 2.0 * n * n * n, [&] {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  });
  state.counters["threads"] = vqgrasp::num_threads();
}

struct Layer {
  const char* name;
  std::int64_t in_channels, out_channels, size, kernel, padding, dilation;
};

constexpr Layer kLayers[] = {
    {"conv11x11_3to16_300", 3, 16, 300, 11, 5, 1}, {"conv5x5_16to16_300", 16, 16, 300, 5, 2, 1},
    {"conv5x5_16to16_150", 16, 16, 150, 5, 2, 1},  {"dil2_5x5_16to32_75", 16, 32, 75, 5, 4, 2},
    {"dil4_5x5_32to32_75", 32, 32, 75, 5, 8, 4},   {"conv3x3_32to16_150", 32, 16, 150, 3, 1, 1},
    {"conv3x3_16to16_300", 16, 16, 300, 3, 1, 1},
};

ConvGeometry geometry(const Layer& l) {
  ConvGeometry g;
  g.batch = 8;
  g.image_channels = l.in_channels;
  g.image_height = g.image_width = l.size;
  g.column_channels = l.out_channels;
  g.column_height = g.column_width = l.size;
  g.kernel_height = g.kernel_width = l.kernel;
  g.padding = l.padding;
  g.dilation = l.dilation;
  return g;
}

std::vector<float> random_buffer(std::int64_t n, vqgrasp::Generator& gen) {
  std::vector<float> v(static_cast<std::size_t>(n));
  for (float& x : v) x = gen.uniform(-1.0f, 1.0f);
  return v;
}

void BM_ConvForward(benchmark::State& state, Layer layer) {
  const ConvGeometry g = geometry(layer);
  vqgrasp::Generator gen(1);
  const auto image = random_buffer(g.batch * g.image_size(), gen);
  const auto weight = random_buffer(g.column_channels * g.patch_size(), gen);
  const auto bias = random_buffer(g.column_channels, gen);
  std::vector<float> out(static_cast<std::size_t>(g.batch * g.column_channels * g.column_plane()));
  run_timed(state, 2.0 * g.macs(), [&] {
    vqgrasp::kernels::forward(g, image.data(), weight.data(), bias.data(), out.data());
    benchmark::DoNotOptimize(out.data());
  });
}

void BM_ConvBackward(benchmark::State& state, Layer layer) {
  const ConvGeometry g = geometry(layer);
  vqgrasp::Generator gen(2);
  const auto image = random_buffer(g.batch * g.image_size(), gen);
  const auto weight = random_buffer(g.column_channels * g.patch_size(), gen);
  const auto grad = random_buffer(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> image_grad(image.size()), weight_grad(weight.size());
  run_timed(state, 4.0 * g.macs(), [&] {
    vqgrasp::kernels::backward_image(g, grad.data(), weight.data(), image_grad.data());
    vqgrasp::kernels::backward_weight(g, image.data(), grad.data(), weight_grad.data());
    benchmark::DoNotOptimize(image_grad.data());
    benchmark::DoNotOptimize(weight_grad.data());
  });
}
}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("EigenMatmul2048", BM_EigenMatmul2048)
      ->Unit(benchmark::kMillisecond);
  for (const Layer& l : kLayers) {
    benchmark::RegisterBenchmark((std::string("forward/") + l.name).c_str(), BM_ConvForward, l)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("backward/") + l.name).c_str(), BM_ConvBackward, l)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
