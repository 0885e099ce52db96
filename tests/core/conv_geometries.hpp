// What the oneDNN convolution tests share: random conv2d and conv_transpose2d geometries small
// enough for the naive reference loops, random buffers, a geometry's description, and an op's
// output with its gradients through autograd.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "core/conv_kernels.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::kernels::conv_testing {

inline std::int64_t draw(Generator& gen, std::int64_t low, std::int64_t high) {  // [low, high]
  return low +
         static_cast<std::int64_t>(gen.uniform_int(static_cast<std::uint64_t>(high - low + 1)));
}

inline std::vector<float> random_vector(std::int64_t n, Generator& gen) {
  std::vector<float> v(static_cast<std::size_t>(n));
  for (float& x : v) x = gen.uniform(-1.0f, 1.0f);
  return v;
}

inline std::vector<double> as_double(const std::vector<float>& v) {
  return {v.begin(), v.end()};
}

// A window (kernel 1-5 by 1-5, stride 1-3, dilation 1-4, padding 0-4), channels 1-33 and a batch
// of 1-3, small enough for the naive loops; the image and column sizes are left to the caller.
inline ConvGeometry random_window(Generator& gen) {
  ConvGeometry g;
  g.batch = draw(gen, 1, 3);
  g.image_channels = draw(gen, 1, 33);
  g.column_channels = draw(gen, 1, 33);
  g.kernel_height = draw(gen, 1, 5);
  g.kernel_width = draw(gen, 1, 5);
  g.stride = draw(gen, 1, 3);
  g.dilation = draw(gen, 1, 4);
  g.padding = draw(gen, 0, 4);
  return g;
}

// conv2d's geometry: an odd or even image of 1-25 pixels a side, the columns as conv2d sizes
// them (the window's last stride may leave image rows unread).
inline bool conv2d_geometry(Generator& gen, ConvGeometry& g) {
  g = random_window(gen);
  g.image_height = draw(gen, 1, 25);
  g.image_width = draw(gen, 1, 25);
  const auto columns = [&](std::int64_t size, std::int64_t k) {
    return (size + 2 * g.padding - g.dilation * (k - 1) - 1) / g.stride + 1;
  };
  if (g.image_height + 2 * g.padding < g.dilation * (g.kernel_height - 1) + 1) return false;
  if (g.image_width + 2 * g.padding < g.dilation * (g.kernel_width - 1) + 1) return false;
  g.column_height = columns(g.image_height, g.kernel_height);
  g.column_width = columns(g.image_width, g.kernel_width);
  return true;
}

// conv_transpose2d's geometry: columns (its input) of 1-12 a side, the image (its output) as
// conv_transpose2d sizes it with an output_padding below the stride or the dilation.
inline bool transposed_geometry(Generator& gen, ConvGeometry& g) {
  g = random_window(gen);
  g.column_height = draw(gen, 1, 12);
  g.column_width = draw(gen, 1, 12);
  const std::int64_t output_padding = draw(gen, 0, std::max(g.stride, g.dilation) - 1);
  const auto image = [&](std::int64_t columns, std::int64_t k) {
    return (columns - 1) * g.stride - 2 * g.padding + g.dilation * (k - 1) + output_padding + 1;
  };
  g.image_height = image(g.column_height, g.kernel_height);
  g.image_width = image(g.column_width, g.kernel_width);
  return g.image_height >= 1 && g.image_width >= 1;
}

inline std::string describe(const ConvGeometry& g) {
  const auto s = [](std::int64_t v) { return std::to_string(v); };
  return "batch " + s(g.batch) + ", image " + s(g.image_channels) + "x" + s(g.image_height) + "x" +
         s(g.image_width) + ", columns " + s(g.column_channels) + "x" + s(g.column_height) + "x" +
         s(g.column_width) + ", kernel " + s(g.kernel_height) + "x" + s(g.kernel_width) +
         ", stride " + s(g.stride) + ", padding " + s(g.padding) + ", dilation " + s(g.dilation);
}

// Draws geometries with `make` until `count` that oneDNN takes fit the naive loops' budget, and
// calls check(geometry, seed, description) on each.
template <typename Make, typename Check>
void check_random_geometries(Make make, int count, std::uint64_t seed, Check check) {
  Generator gen(seed);
  int checked = 0;
  while (checked < count) {
    ConvGeometry g;
    if (!make(gen, g) || g.macs() > 4e5 || !onednn::applies(g)) continue;
    check(g, seed + static_cast<std::uint64_t>(checked), describe(g));
    if (::testing::Test::HasFatalFailure()) return;
    ++checked;
  }
}

// GGCNN2's first layer shape and a 32-channel dilated one, larger than the random ones, where
// oneDNN takes its JIT kernels and blocked layouts rather than its reference ones.
inline ConvGeometry first_layer() {
  ConvGeometry g;
  g.batch = 2;
  g.image_channels = 3;
  g.column_channels = 16;
  g.image_height = g.image_width = g.column_height = g.column_width = 40;
  g.kernel_height = g.kernel_width = 11;
  g.padding = 5;
  return g;
}

inline ConvGeometry dilated_layer() {
  ConvGeometry g = first_layer();
  g.image_channels = g.column_channels = 32;
  g.image_height = g.image_width = g.column_height = g.column_width = 19;
  g.kernel_height = g.kernel_width = 5;
  g.dilation = 4;
  g.padding = 8;
  return g;
}

struct Gradients {
  std::vector<float> out, x, weight, bias;
};

// The output of op(x, w, b) and the gradients of sum(out * probe), a fixed random probe, with the
// weight frozen when `train_weight` is off (the bias's gradient then comes without the weight's,
// and `weight` stays empty).
template <typename Op>
Gradients op_gradients(Op op, const Tensor& x, const Tensor& w, const Tensor& b,
                       bool train_weight = true) {
  Tensor xl = x.clone().set_requires_grad(true), wl = w.clone().set_requires_grad(train_weight),
         bl = b.clone().set_requires_grad(true);
  Tensor out = op(xl, wl, bl);
  Generator gen(7);
  Tensor probe = Tensor::uniform(out.shape(), -1.0f, 1.0f, gen);
  out.backward(probe);
  Gradients g{out.to_vector(), xl.grad().to_vector(), {}, bl.grad().to_vector()};
  if (train_weight) g.weight = wl.grad().to_vector();
  return g;
}

}  // namespace vqgrasp::kernels::conv_testing
