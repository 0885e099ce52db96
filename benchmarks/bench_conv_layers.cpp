// Every GGCNN2 convolution shape: the forward at batch 8 (training) and 1 (inference) by each
// kernel, the im2col GEMM and the direct one, and the backward (input and weight gradients) at
// batch 8 (and the input gradient alone by im2col and by the direct kernel); GGCNN's and the
// VQ-VAE's transposed convolutions by im2col + col2im and by output phase (a GEMM or the direct
// kernel per phase), and the strided layers' forward and gradients; in GFLOP/s and as a
// fraction of the machine's Eigen float matrix-multiply rate, measured first in the same run (a
// 2048^3 product at the same thread count). Each pass also by the kernels conv2d dispatches to
// (`_own`) and, in builds with VQG_WITH_ONEDNN, by oneDNN (`_onednn`, its reorders to and from
// the blocked layouts included, as conv2d pays them) and, on a CPU with AVX-512 BF16, by oneDNN
// in bf16 (`_bf16`: the reorders that round the inputs to bfloat16 included), for an A/B of the
// engines and precisions:
//
//   build/bin/bench_conv_layers --benchmark_filter='_own/|_onednn/|_bf16/'
//
// and the same engines alternating within each iteration on issue 41's layers (`engines_`: each
// engine's GFLOP/s and speed-up over the own kernels, fair on a busy machine):
//
//   VQG_THREADS=1 build/bin/bench_conv_layers --benchmark_filter=^engines_
//
//   build/bin/bench_conv_layers [--benchmark_min_time=1]   (VQG_THREADS sets the thread count)
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>

#include "core/conv_kernels.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/config.hpp"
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
    {"conv11x11_3to16_300", 3, 16, 300, 11, 5, 1},
    {"conv5x5_16to16_300", 16, 16, 300, 5, 2, 1},
    {"conv5x5_16to16_150", 16, 16, 150, 5, 2, 1},
    {"dil2_5x5_16to32_75", 16, 32, 75, 5, 4, 2},
    {"dil4_5x5_32to32_75", 32, 32, 75, 5, 8, 4},
    {"conv3x3_32to16_150", 32, 16, 150, 3, 1, 1},
    {"conv3x3_16to16_300", 16, 16, 300, 3, 1, 1},
    // The VQ-VAE's and GR-ConvNet3's 3x3 convolutions at 300 px: their wide layer and the
    // VQ-VAE's residual blocks.
    {"conv3x3_128to128_75", 128, 128, 75, 3, 1, 1},
    {"conv3x3_128to32_75", 128, 32, 75, 3, 1, 1},
    // GGCNN2's four 1x1 heads: one output channel each, or the four as one conv.
    {"head1x1_16to1_300", 16, 1, 300, 1, 0, 1},
    {"heads1x1_16to4_300", 16, 4, 300, 1, 0, 1},
    // GGCNN's four 2x2 heads as one conv, on its last transposed convolution's 301 x 301.
    {"ggcnn_heads2x2_32to4_301", 32, 4, 301, 2, 0, 1},
};

ConvGeometry geometry(const Layer& l, std::int64_t batch) {
  ConvGeometry g;
  g.batch = batch;
  g.image_channels = l.in_channels;
  g.image_height = g.image_width = l.size;
  g.column_channels = l.out_channels;
  g.column_height = g.column_width = l.size + 2 * l.padding - l.dilation * (l.kernel - 1);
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

using ForwardKernel = void (*)(const ConvGeometry&, const float*, const float*, const float*,
                               float*);

void BM_ConvForward(benchmark::State& state, ConvGeometry g, ForwardKernel kernel) {
  vqgrasp::Generator gen(1);
  const auto image = random_buffer(g.batch * g.image_size(), gen);
  const auto weight = random_buffer(g.column_channels * g.patch_size(), gen);
  const auto bias = random_buffer(g.column_channels, gen);
  std::vector<float> out(static_cast<std::size_t>(g.batch * g.column_channels * g.column_plane()));
  run_timed(state, 2.0 * g.macs(), [&] {
    kernel(g, image.data(), weight.data(), bias.data(), out.data());
    benchmark::DoNotOptimize(out.data());
  });
}

// The transposed convolutions of GGCNN and of the VQ-VAE's decoder at 300x300 (their forward is
// backward_image, as is the input gradient of a strided conv2d).
struct TransposedLayer {
  const char* name;
  std::int64_t in_channels, out_channels, in_size, out_size, kernel, stride, padding;
};

constexpr TransposedLayer kTransposedLayers[] = {
    {"convt3x3_s2_8to8_25", 8, 8, 25, 50, 3, 2, 1},
    {"convt5x5_s2_8to16_50", 8, 16, 50, 100, 5, 2, 2},
    {"convt9x9_s3_16to32_100", 16, 32, 100, 301, 9, 3, 3},
    {"convt4x4_s2_128to64_75", 128, 64, 75, 150, 4, 2, 1},
    {"convt4x4_s2_64to3_150", 64, 3, 150, 300, 4, 2, 1},
};

ConvGeometry geometry(const TransposedLayer& l, std::int64_t batch) {
  ConvGeometry g;
  g.batch = batch;
  g.column_channels = l.in_channels;
  g.column_height = g.column_width = l.in_size;
  g.image_channels = l.out_channels;
  g.image_height = g.image_width = l.out_size;
  g.kernel_height = g.kernel_width = l.kernel;
  g.stride = l.stride;
  g.padding = l.padding;
  return g;
}

// The strided convolutions' forward at batch 8: GGCNN's and the VQ-VAE encoder's, and the
// transposed layers' input gradients (a conv2d forward with the transposed layer's geometry).
constexpr TransposedLayer kStridedForwardLayers[] = {
    // name, columns (output) channels, image (input) channels, output size, input size, ...
    {"ggcnn_conv9x9_s3_4to32_300", 32, 4, 100, 300, 9, 3, 3},
    {"ggcnn_conv5x5_s2_32to16_100", 16, 32, 50, 100, 5, 2, 2},
    {"ggcnn_conv3x3_s2_16to8_50", 8, 16, 25, 50, 3, 2, 1},
    {"vqvae_conv4x4_s2_3to64_300", 64, 3, 150, 300, 4, 2, 1},
    {"vqvae_conv4x4_s2_64to128_150", 128, 64, 75, 150, 4, 2, 1},
    {"grad_of_convt9x9_s3_16to32_100", 16, 32, 100, 301, 9, 3, 3},
    {"grad_of_convt5x5_s2_8to16_50", 8, 16, 50, 100, 5, 2, 2},
    {"grad_of_convt4x4_s2_128to64_75", 128, 64, 75, 150, 4, 2, 1},
};

using ImageKernel = void (*)(const ConvGeometry&, const float*, const float*, float*);

void BM_TransposedForward(benchmark::State& state, TransposedLayer layer, std::int64_t batch,
                          ImageKernel kernel) {
  const ConvGeometry g = geometry(layer, batch);
  vqgrasp::Generator gen(3);
  const auto input = random_buffer(g.batch * g.column_channels * g.column_plane(), gen);
  const auto weight = random_buffer(g.column_channels * g.patch_size(), gen);
  std::vector<float> out(static_cast<std::size_t>(g.batch * g.image_size()));
  run_timed(state, 2.0 * g.macs(), [&] {
    kernel(g, input.data(), weight.data(), out.data());
    benchmark::DoNotOptimize(out.data());
  });
}

void BM_InputGradient(benchmark::State& state, Layer layer, ImageKernel kernel) {
  const ConvGeometry g = geometry(layer, 8);
  vqgrasp::Generator gen(4);
  const auto weight = random_buffer(g.column_channels * g.patch_size(), gen);
  const auto grad = random_buffer(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> image_grad(static_cast<std::size_t>(g.batch * g.image_size()));
  run_timed(state, 2.0 * g.macs(), [&] {
    kernel(g, grad.data(), weight.data(), image_grad.data());
    benchmark::DoNotOptimize(image_grad.data());
  });
}

using WeightKernel = void (*)(const ConvGeometry&, const float*, const float*, float*);

void BM_WeightGradient(benchmark::State& state, ConvGeometry g, WeightKernel kernel) {
  vqgrasp::Generator gen(5);
  const auto image = random_buffer(g.batch * g.image_size(), gen);
  const auto grad = random_buffer(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> weight_grad(static_cast<std::size_t>(g.column_channels * g.patch_size()));
  run_timed(state, 2.0 * g.macs(), [&] {
    kernel(g, image.data(), grad.data(), weight_grad.data());
    benchmark::DoNotOptimize(weight_grad.data());
  });
}

#if VQG_WITH_ONEDNN
// oneDNN's passes in precision P, as the kernel types above.
template <vqgrasp::ConvPrecision P>
void onednn_forward(const ConvGeometry& g, const float* image, const float* weight,
                    const float* bias, float* columns) {
  vqgrasp::kernels::onednn::forward(g, image, weight, bias, columns, P);
}

template <vqgrasp::ConvPrecision P>
void onednn_input_grad(const ConvGeometry& g, const float* column_grad, const float* weight,
                       float* image_grad) {
  vqgrasp::kernels::onednn::backward_image(g, column_grad, weight, image_grad, P);
}

template <vqgrasp::ConvPrecision P>
void onednn_weight_grad(const ConvGeometry& g, const float* image, const float* column_grad,
                        float* weight_grad) {
  vqgrasp::kernels::onednn::backward_weight(g, image, column_grad, weight_grad, nullptr, P);
}
#endif

// The passes of one engine, to register side by side.
struct Engine {
  const char* name;
  ForwardKernel forward;
  ImageKernel backward_image;
  WeightKernel backward_weight;
};

std::vector<Engine> engines() {
  std::vector<Engine> list{{"own", vqgrasp::kernels::forward, vqgrasp::kernels::backward_image,
                            vqgrasp::kernels::backward_weight}};
#if VQG_WITH_ONEDNN
  using vqgrasp::ConvPrecision;
  list.push_back({"onednn", onednn_forward<ConvPrecision::fp32>,
                  onednn_input_grad<ConvPrecision::fp32>, onednn_weight_grad<ConvPrecision::fp32>});
  if (vqgrasp::bf16_available())  // bf16 inputs, float32 sums and outputs
    list.push_back({"bf16", onednn_forward<ConvPrecision::bf16>,
                    onednn_input_grad<ConvPrecision::bf16>,
                    onednn_weight_grad<ConvPrecision::bf16>});
#endif
  return list;
}

enum class Pass { forward, input_grad, weight_grad };

// One pass of a layer by every engine in turn within each iteration (own, oneDNN fp32, oneDNN
// bf16, ...), so that a busy machine slows each alike: each engine's GFLOP/s and its time's ratio
// to the own kernels' ("<engine>_speedup").
void BM_Engines(benchmark::State& state, ConvGeometry g, Pass pass) {
  vqgrasp::Generator gen(6);
  const auto image = random_buffer(g.batch * g.image_size(), gen);
  const auto weight = random_buffer(g.column_channels * g.patch_size(), gen);
  const auto bias = random_buffer(g.column_channels, gen);
  const auto grad = random_buffer(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> out(grad.size()), image_grad(image.size()), weight_grad(weight.size());
  const std::vector<Engine> list = engines();
  const auto run = [&](const Engine& e) {
    if (pass == Pass::forward) e.forward(g, image.data(), weight.data(), bias.data(), out.data());
    if (pass == Pass::input_grad)
      e.backward_image(g, grad.data(), weight.data(), image_grad.data());
    if (pass == Pass::weight_grad)
      e.backward_weight(g, image.data(), grad.data(), weight_grad.data());
    benchmark::ClobberMemory();
  };
  for (const Engine& e : list) run(e);  // untimed: oneDNN makes its primitives on first use
  std::vector<double> seconds(list.size(), 0.0);
  for (auto _ : state)
    for (std::size_t e = 0; e < list.size(); ++e) {
      const auto start = std::chrono::steady_clock::now();
      run(list[e]);
      seconds[e] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  const double gflop = 2.0 * g.macs() * 1e-9 * static_cast<double>(state.iterations());
  for (std::size_t e = 0; e < list.size(); ++e) {
    state.counters[std::string(list[e].name) + "_GFLOP/s"] = gflop / std::max(seconds[e], 1e-12);
    if (e > 0) state.counters[std::string(list[e].name) + "_speedup"] = seconds[0] / seconds[e];
  }
}

void BM_ConvBackward(benchmark::State& state, Layer layer) {
  const ConvGeometry g = geometry(layer, 8);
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
    const std::string name = l.name;
    for (std::int64_t batch : {8, 1}) {
      const std::string prefix = "forward_b" + std::to_string(batch);
      benchmark::RegisterBenchmark((prefix + "_im2col/" + name).c_str(), BM_ConvForward,
                                   geometry(l, batch), vqgrasp::kernels::im2col_forward)
          ->Unit(benchmark::kMillisecond);
      // on every layer, where it is not taken too, to show where it loses
      benchmark::RegisterBenchmark((prefix + "_direct/" + name).c_str(), BM_ConvForward,
                                   geometry(l, batch), vqgrasp::kernels::direct_forward)
          ->Unit(benchmark::kMillisecond);
    }
    for (const Engine& e : engines()) {
      const std::string suffix = std::string("_") + e.name + "/" + name;
      for (std::int64_t batch : {8, 1})
        benchmark::RegisterBenchmark(("forward_b" + std::to_string(batch) + suffix).c_str(),
                                     BM_ConvForward, geometry(l, batch), e.forward)
            ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("weight_grad_b8" + suffix).c_str(), BM_WeightGradient,
                                   geometry(l, 8), e.backward_weight)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("input_grad_b8" + suffix).c_str(), BM_InputGradient, l,
                                   e.backward_image)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("backward/" + name).c_str(), BM_ConvBackward, l)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("weight_grad_b8_im2col/" + name).c_str(), BM_WeightGradient,
                                 geometry(l, 8), vqgrasp::kernels::im2col_backward_weight)
        ->Unit(benchmark::kMillisecond);
    if (geometry(l, 8).stride == 1)  // where it is not taken too, to show where it loses
      benchmark::RegisterBenchmark(("weight_grad_b8_direct/" + name).c_str(), BM_WeightGradient,
                                   geometry(l, 8), vqgrasp::kernels::direct_backward_weight)
          ->Unit(benchmark::kMillisecond);
    // Every layer's output covers its input, as direct_backward_image needs.
    benchmark::RegisterBenchmark(("input_grad_b8_im2col/" + name).c_str(), BM_InputGradient, l,
                                 vqgrasp::kernels::im2col_backward_image)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("input_grad_b8_direct/" + name).c_str(), BM_InputGradient, l,
                                 vqgrasp::kernels::direct_backward_image)
        ->Unit(benchmark::kMillisecond);
  }
  for (const TransposedLayer& l : kTransposedLayers)
    for (std::int64_t batch : {8, 1}) {
      const std::string prefix = "transposed_b" + std::to_string(batch);
      for (const Engine& e : engines())
        benchmark::RegisterBenchmark((prefix + "_" + e.name + "/" + l.name).c_str(),
                                     BM_TransposedForward, l, batch, e.backward_image)
            ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark((prefix + "_im2col/" + l.name).c_str(), BM_TransposedForward, l,
                                   batch, vqgrasp::kernels::im2col_backward_image)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark((prefix + "_phases/" + l.name).c_str(), BM_TransposedForward, l,
                                   batch, vqgrasp::kernels::phase_backward_image)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark((prefix + "_phases_direct/" + l.name).c_str(),
                                   BM_TransposedForward, l, batch,
                                   vqgrasp::kernels::phase_direct_backward_image)
          ->Unit(benchmark::kMillisecond);
    }
  for (const TransposedLayer& l : kStridedForwardLayers) {
    for (const Engine& e : engines()) {
      const std::string suffix = std::string("_") + e.name + "/" + l.name;
      benchmark::RegisterBenchmark(("strided_forward_b8" + suffix).c_str(), BM_ConvForward,
                                   geometry(l, 8), e.forward)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("strided_input_grad_b8" + suffix).c_str(), BM_TransposedForward,
                                   l, 8, e.backward_image)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("strided_weight_grad_b8" + suffix).c_str(), BM_WeightGradient,
                                   geometry(l, 8), e.backward_weight)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("strided_forward_b8_im2col/" + std::string(l.name)).c_str(),
                                 BM_ConvForward, geometry(l, 8), vqgrasp::kernels::im2col_forward)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("strided_forward_b8_phases/" + std::string(l.name)).c_str(),
                                 BM_ConvForward, geometry(l, 8), vqgrasp::kernels::phase_forward)
        ->Unit(benchmark::kMillisecond);
    // Their input gradient: backward_image, as a transposed convolution's forward.
    benchmark::RegisterBenchmark(("strided_input_grad_b8_phases/" + std::string(l.name)).c_str(),
                                 BM_TransposedForward, l, 8, vqgrasp::kernels::phase_backward_image)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        ("strided_input_grad_b8_phases_direct/" + std::string(l.name)).c_str(),
        BM_TransposedForward, l, 8, vqgrasp::kernels::phase_direct_backward_image)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("strided_weight_grad_b8_im2col/" + std::string(l.name)).c_str(),
                                 BM_WeightGradient, geometry(l, 8),
                                 vqgrasp::kernels::im2col_backward_weight)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("strided_weight_grad_b8_phases/" + std::string(l.name)).c_str(),
                                 BM_WeightGradient, geometry(l, 8),
                                 vqgrasp::kernels::phase_backward_weight)
        ->Unit(benchmark::kMillisecond);
  }
  // The engines alternating, on the layers of issue 41's table: GGCNN2's 11x11 first layer, its
  // 5x5 and 3x3 16-channel layers at 300 px and its dilated one, the VQ-VAE's 128-channel 3x3,
  // GGCNN2's and GGCNN's heads (4 output channels), and GGCNN's 9x9 stride-3 transposed
  // convolution (its forward is backward_image, its input gradient the forward).
  const std::pair<const char*, Pass> passes[] = {{"forward", Pass::forward},
                                                 {"input_grad", Pass::input_grad},
                                                 {"weight_grad", Pass::weight_grad}};
  for (const Layer& l : kLayers)
    for (const char* name :
         {"conv11x11_3to16_300", "conv5x5_16to16_300", "conv3x3_16to16_300", "conv3x3_128to128_75",
          "dil4_5x5_32to32_75", "heads1x1_16to4_300", "ggcnn_heads2x2_32to4_301"})
      if (std::string(l.name) == name)
        for (const auto& [pass_name, pass] : passes)
          benchmark::RegisterBenchmark(
              ("engines_" + std::string(pass_name) + "_b8/" + l.name).c_str(), BM_Engines,
              geometry(l, 8), pass)
              ->Unit(benchmark::kMillisecond);
  const TransposedLayer& convt9x9 = kTransposedLayers[2];
  for (const auto& [pass_name, pass] :
       {std::pair{"forward", Pass::input_grad}, std::pair{"input_grad", Pass::forward},
        std::pair{"weight_grad", Pass::weight_grad}})
    benchmark::RegisterBenchmark(
        ("engines_transposed_" + std::string(pass_name) + "_b8/" + convt9x9.name).c_str(),
        BM_Engines, geometry(convt9x9, 8), pass)
        ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
