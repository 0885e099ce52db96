// The oneDNN convolution engine against the naive reference kernels on random geometries (values,
// input, weight and bias gradients; conv2d's strides, paddings and dilations and
// conv_transpose2d's output_padding), at one thread and at two; and conv2d / conv_transpose2d on
// oneDNN against the own engine through the public ops and autograd; the blocked copies one pass
// keeps for the next; activations passed from layer to layer in oneDNN's layout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "conv_geometries.hpp"
#include "core/conv_kernels.hpp"
#include "core/layout_twin.hpp"
#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/pool.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/core/resize.hpp"
#include "vqgrasp/core/shape_ops.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::kernels {
namespace {
using namespace conv_testing;

// Within float rounding of a sum of a few thousand terms of size 1.
void expect_close(const std::vector<float>& got, const std::vector<double>& want,
                  const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], want[i], 2e-4 * (1.0 + std::fabs(want[i]))) << what << " element " << i;
}

// oneDNN's three passes (the weight gradient with the bias's) against the reference kernels and
// a plain sum, at one thread and at two.
void check_against_reference(const ConvGeometry& g, std::uint64_t seed, const std::string& what) {
  Generator gen(seed);
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto bias = random_vector(g.column_channels, gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> columns(column_grad.size()), image_grad(image.size()),
      weight_grad(weight.size());
  reference::forward(g, image.data(), weight.data(), bias.data(), columns.data());
  const auto want_columns = as_double(columns);
  reference::backward_image(g, column_grad.data(), weight.data(), image_grad.data());
  const auto want_image_grad = as_double(image_grad);
  reference::backward_weight(g, image.data(), column_grad.data(), weight_grad.data());
  const auto want_weight_grad = as_double(weight_grad);
  std::vector<double> want_bias_grad(bias.size(), 0.0);
  for (std::size_t e = 0; e < column_grad.size(); ++e)
    want_bias_grad[e / static_cast<std::size_t>(g.column_plane()) %
                   static_cast<std::size_t>(g.column_channels)] += column_grad[e];

  for (int threads : {1, 2}) {
    set_num_threads(threads);
    const std::string where = what + " at " + std::to_string(threads) + " thread(s)";
    std::vector<float> bias_grad(bias.size());
    onednn::forward(g, image.data(), weight.data(), bias.data(), columns.data());
    expect_close(columns, want_columns, where + ": forward");
    onednn::forward(g, image.data(), weight.data(), nullptr, columns.data());
    for (std::size_t e = 0; e < columns.size(); ++e)
      columns[e] += bias[e / static_cast<std::size_t>(g.column_plane()) %
                         static_cast<std::size_t>(g.column_channels)];
    expect_close(columns, want_columns, where + ": forward without bias");
    onednn::backward_image(g, column_grad.data(), weight.data(), image_grad.data());
    expect_close(image_grad, want_image_grad, where + ": input gradient");
    onednn::backward_weight(g, image.data(), column_grad.data(), weight_grad.data(),
                            bias_grad.data());
    expect_close(weight_grad, want_weight_grad, where + ": weight gradient");
    expect_close(bias_grad, want_bias_grad, where + ": bias gradient");
    onednn::backward_weight(g, image.data(), column_grad.data(), weight_grad.data(), nullptr);
    expect_close(weight_grad, want_weight_grad, where + ": weight gradient without bias");
  }
  set_num_threads(0);
}

}  // namespace

// oneDNN takes every conv2d geometry, and a transposed one only where the output_padding is
// below stride + padding.
TEST(ConvOneDnn, AppliesWhereTheImageEndsWithinAStrideOfTheWindow) {
  Generator gen(10);
  for (int k = 0; k < 200; ++k) {
    ConvGeometry g;
    if (conv2d_geometry(gen, g)) {
      EXPECT_TRUE(onednn::applies(g)) << describe(g);
    }
  }
  ConvGeometry t;  // conv_transpose2d stride 1, padding 0, dilation 3, output_padding 2 or 0
  t.image_channels = t.column_channels = 2;
  t.column_height = t.column_width = 5;
  t.kernel_height = t.kernel_width = 3;
  t.dilation = 3;
  t.image_height = t.image_width = 4 + 6 + 2 + 1;
  EXPECT_FALSE(onednn::applies(t));
  t.image_height = t.image_width = 4 + 6 + 1;
  EXPECT_TRUE(onednn::applies(t));
}

TEST(ConvOneDnn, Conv2dGeometriesMatchTheReference) {
  check_random_geometries(conv2d_geometry, 60, 11, check_against_reference);
}

TEST(ConvOneDnn, TransposedGeometriesMatchTheReference) {
  check_random_geometries(transposed_geometry, 60, 12, check_against_reference);
}

// Layers larger than the random ones, where oneDNN takes its JIT kernels and blocked layouts.
TEST(ConvOneDnn, ModelSizedLayersMatchTheReference) {
  check_against_reference(first_layer(), 21, "11x11 3 to 16");
  check_against_reference(dilated_layer(), 22, "5x5 dilation 4, 32 to 32");
}

// The blocked copies a pass keeps (ConvCopies) serve the later passes over the same buffers, with
// the bits a fresh conversion gives, and only those buffers in that layout: another buffer of the
// same shape, or the same buffer in bf16, is converted anew.
TEST(ConvOneDnn, KeptCopiesServeLaterPassesOverTheSameBuffers) {
  ConvGeometry g = dilated_layer();  // 32 channels, 3x3 undilated: blocked layouts on AVX2 and up
  g.kernel_height = g.kernel_width = 3;
  g.dilation = g.padding = 1;
  Generator gen(41);
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto other_image = random_vector(g.batch * g.image_size(), gen);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  std::vector<float> columns(column_grad.size()), fresh_columns(columns.size());
  std::vector<float> image_grad(image.size()), fresh_image_grad(image.size());
  std::vector<float> weight_grad(weight.size()), fresh_weight_grad(weight.size());
  std::vector<float> bias_grad(g.column_channels), fresh_bias_grad(g.column_channels);
  set_num_threads(1);
  ConvCopies copies;
  onednn::forward(g, image.data(), weight.data(), nullptr, columns.data(), ConvPrecision::fp32,
                  &copies);
  if (copies.copies.empty()) {
    set_num_threads(0);
    GTEST_SKIP() << "oneDNN runs this layer in the plain layout on this CPU: nothing to keep";
  }
  EXPECT_EQ(copies.copies.size(), 1u) << "the forward keeps its image's copy";
  onednn::backward_image(g, column_grad.data(), weight.data(), image_grad.data(),
                         ConvPrecision::fp32, &copies);
  EXPECT_EQ(copies.copies.size(), 2u) << "the input gradient adds the column gradient's";
  onednn::backward_weight(g, image.data(), column_grad.data(), weight_grad.data(), nullptr,
                          ConvPrecision::fp32, &copies);
  EXPECT_EQ(copies.copies.size(), 2u) << "the weight gradient reads both from the copies";
  onednn::forward(g, image.data(), weight.data(), nullptr, fresh_columns.data());
  onednn::backward_image(g, column_grad.data(), weight.data(), fresh_image_grad.data());
  onednn::backward_weight(g, image.data(), column_grad.data(), fresh_weight_grad.data(), nullptr);
  EXPECT_EQ(columns, fresh_columns);
  EXPECT_EQ(image_grad, fresh_image_grad);
  EXPECT_EQ(weight_grad, fresh_weight_grad);

  onednn::backward_weight(g, other_image.data(), column_grad.data(), weight_grad.data(), nullptr,
                          ConvPrecision::fp32, &copies);
  EXPECT_EQ(copies.copies.size(), 3u) << "another image is converted, not taken for the kept one";
  onednn::backward_weight(g, other_image.data(), column_grad.data(), fresh_weight_grad.data(),
                          nullptr);
  EXPECT_EQ(weight_grad, fresh_weight_grad);
  // With the bias's gradient (oneDNN may choose other layouts for it): the same bits either way.
  onednn::backward_weight(g, image.data(), column_grad.data(), weight_grad.data(), bias_grad.data(),
                          ConvPrecision::fp32, &copies);
  onednn::backward_weight(g, image.data(), column_grad.data(), fresh_weight_grad.data(),
                          fresh_bias_grad.data());
  EXPECT_EQ(weight_grad, fresh_weight_grad);
  EXPECT_EQ(bias_grad, fresh_bias_grad);
  if (onednn::bf16_available()) {
    const std::size_t before = copies.copies.size();
    onednn::backward_weight(g, image.data(), column_grad.data(), weight_grad.data(), nullptr,
                            ConvPrecision::bf16, &copies);
    EXPECT_EQ(copies.copies.size(), before + 2) << "bf16 wants copies of its own";
    onednn::backward_weight(g, image.data(), column_grad.data(), fresh_weight_grad.data(), nullptr,
                            ConvPrecision::bf16);
    EXPECT_EQ(weight_grad, fresh_weight_grad);
  }
  set_num_threads(0);
}
}  // namespace vqgrasp::kernels

namespace vqgrasp {
namespace {
using kernels::conv_testing::Gradients;

// op's output and gradients on the engine given (conv_testing::op_gradients).
template <typename Op>
Gradients run(ConvEngine engine, Op op, const Tensor& x, const Tensor& w, const Tensor& b,
              bool train_weight) {
  set_conv_engine(engine);
  return kernels::conv_testing::op_gradients(op, x, w, b, train_weight);
}

void expect_same(const std::vector<float>& a, const std::vector<float>& b,
                 const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_NEAR(a[i], b[i], 2e-4f * (1.0f + std::fabs(b[i]))) << what << " element " << i;
}

template <typename Op>
void expect_engines_agree(Op op, const Tensor& x, const Tensor& w, const Tensor& b,
                          const std::string& what) {
  for (bool train_weight : {true, false}) {
    const Gradients onednn = run(ConvEngine::onednn, op, x, w, b, train_weight);
    const Gradients own = run(ConvEngine::own, op, x, w, b, train_weight);
    const std::string where = what + (train_weight ? "" : ", weight frozen");
    expect_same(onednn.out, own.out, where + ": output");
    expect_same(onednn.x, own.x, where + ": input gradient");
    expect_same(onednn.weight, own.weight, where + ": weight gradient");
    expect_same(onednn.bias, own.bias, where + ": bias gradient");
  }
}
}  // namespace

// conv2d and conv_transpose2d on oneDNN against the own engine, with 8 channels on every side
// (so every pass runs on oneDNN: in fp32 fewer output channels, or an input gradient into fewer
// channels, are left to the own kernels, conv_engine.cpp) and a non-square window, and with 16
// channels and a square one, which oneDNN runs in blocked layouts with the output gradient's
// copy shared by both backward passes (the stride-1 conv2d's output has its input's shape, so a
// copy served for the wrong buffer would still fit).
TEST(ConvOneDnn, OpsAgreeWithTheOwnEngine) {
  const ConvEngine before = conv_engine();
  Generator gen(31);
  for (const std::int64_t channels : {8, 16}) {
    const std::string size = std::to_string(channels) + " channels, ";
    const std::int64_t window_width = channels == 8 ? 4 : 3;
    const Tensor x = Tensor::uniform({2, channels, 17, 13}, -1.0f, 1.0f, gen);
    const Tensor w = Tensor::uniform({channels, channels, 3, window_width}, -1.0f, 1.0f, gen);
    const Tensor b = Tensor::uniform({channels}, -1.0f, 1.0f, gen);
    for (const Conv2dParams p :
         {Conv2dParams{1, 1, 1}, Conv2dParams{2, 3, 2}, Conv2dParams{3, 0, 1}})
      expect_engines_agree(
          [p](const Tensor& a, const Tensor& wt, const Tensor& bs) { return conv2d(a, wt, bs, p); },
          x, w, b, size + "conv2d stride " + std::to_string(p.stride));
    const Tensor wt = Tensor::uniform({channels, 8, 4, window_width}, -1.0f, 1.0f, gen);
    const Tensor bt = Tensor::uniform({8}, -1.0f, 1.0f, gen);
    // The last: an output_padding oneDNN cannot describe, left to the own kernels.
    for (const ConvTranspose2dParams p :
         {ConvTranspose2dParams{2, 1, 1, 1}, ConvTranspose2dParams{3, 2, 2, 2},
          ConvTranspose2dParams{2, 0, 1, 3}, ConvTranspose2dParams{1, 0, 2, 3}})
      expect_engines_agree([p](const Tensor& a, const Tensor& wk,
                               const Tensor& bs) { return conv_transpose2d(a, wk, bs, p); },
                           x, wt, bt, size + "conv_transpose2d stride " + std::to_string(p.stride));
  }
  set_conv_engine(before);
}

// In bf16 conv2d's and conv_transpose2d's forwards keep their input's copy for the weight
// gradient: their outputs and gradients are, bit for bit, those of oneDNN's passes called one by
// one without copies.
TEST(ConvOneDnn, Bf16OpsGiveTheBitsOfTheirPassesCalledAlone) {
  if (!kernels::onednn::bf16_available())
    GTEST_SKIP() << "this CPU (as oneDNN sees it) has no AVX-512 BF16 instructions";
  const ConvPrecisionScope bf16(ConvPrecision::bf16);
  set_num_threads(1);
  Generator gen(33);
  const Tensor x = Tensor::uniform({2, 16, 21, 19}, -1.0f, 1.0f, gen);
  const Tensor w = Tensor::uniform({16, 16, 3, 3}, -1.0f, 1.0f, gen);
  const Tensor b = Tensor::uniform({16}, -1.0f, 1.0f, gen);
  const auto probe_for = [](const Shape& shape) {
    Generator probe_gen(7);  // op_gradients' output gradient
    return Tensor::uniform(shape, -1.0f, 1.0f, probe_gen).to_vector();
  };
  using kernels::ConvGeometry;
  namespace onednn = kernels::onednn;
  const auto p = ConvPrecision::bf16;
  ConvGeometry g;  // conv2d 3x3, padding 2, dilation 2: 21 x 19 to 21 x 19
  g.batch = 2;
  g.image_channels = g.column_channels = 16;
  g.image_height = g.column_height = 21;
  g.image_width = g.column_width = 19;
  g.kernel_height = g.kernel_width = 3;
  g.padding = g.dilation = 2;
  {
    const Gradients op = kernels::conv_testing::op_gradients(
        [](const Tensor& a, const Tensor& wt, const Tensor& bs) {
          return conv2d(a, wt, bs, Conv2dParams{1, 2, 2});
        },
        x, w, b);
    const auto probe = probe_for({2, 16, 21, 19});
    std::vector<float> out(probe.size()), dx(x.numel()), dw(w.numel()), db(16);
    onednn::forward(g, x.data(), w.data(), b.data(), out.data(), p);
    onednn::backward_image(g, probe.data(), w.data(), dx.data(), p);
    onednn::backward_weight(g, x.data(), probe.data(), dw.data(), db.data(), p);
    EXPECT_EQ(op.out, out);
    EXPECT_EQ(op.x, dx);
    EXPECT_EQ(op.weight, dw);
    EXPECT_EQ(op.bias, db);
  }
  // conv_transpose2d stride 2, padding 1, output_padding 1: x is the columns side, 21 x 19 to
  // 42 x 38.
  g.image_height = 42;
  g.image_width = 38;
  g.stride = 2;
  g.padding = 1;
  g.dilation = 1;
  const Gradients op = kernels::conv_testing::op_gradients(
      [](const Tensor& a, const Tensor& wt, const Tensor& bs) {
        return conv_transpose2d(a, wt, bs, ConvTranspose2dParams{2, 1, 1, 1});
      },
      x, w, b);
  const auto probe = probe_for({2, 16, 42, 38});
  std::vector<float> out(probe.size()), dx(x.numel()), dw(w.numel());
  onednn::backward_image(g, x.data(), w.data(), out.data(), p);
  for (std::size_t e = 0; e < out.size(); ++e) out[e] += b.data()[e / (42 * 38) % 16];
  onednn::forward(g, probe.data(), w.data(), nullptr, dx.data(), p);
  onednn::backward_weight(g, probe.data(), x.data(), dw.data(), nullptr, p);
  EXPECT_EQ(op.out, out);
  EXPECT_EQ(op.x, dx);
  EXPECT_EQ(op.weight, dw);
  set_num_threads(0);
}

// In fp32 the own kernels run, whatever the engine, every pass of a layer with fewer than 8
// output channels (a grasp head) and the input gradient into fewer than 8 channels (of a layer
// reading the 3-channel image; a transposed convolution's forward to 3): the own engine's bits,
// where 8 channels run on oneDNN. In bf16 every pass runs on oneDNN.
TEST(ConvOneDnn, FewChannelPassesStayOnTheOwnKernelsInFp32) {
  const ConvEngine before = conv_engine();
  Generator gen(34);
  const auto layer = [&](std::int64_t inputs, std::int64_t outputs, bool transposed) {
    const Tensor x = Tensor::uniform({2, inputs, 13, 11}, -1.0f, 1.0f, gen);
    const Tensor w = transposed ? Tensor::uniform({inputs, outputs, 4, 4}, -1.0f, 1.0f, gen)
                                : Tensor::uniform({outputs, inputs, 3, 3}, -1.0f, 1.0f, gen);
    const Tensor b = Tensor::uniform({outputs}, -1.0f, 1.0f, gen);
    const auto op = [transposed](const Tensor& a, const Tensor& wt, const Tensor& bs) {
      return transposed ? conv_transpose2d(a, wt, bs, ConvTranspose2dParams{2, 1, 0, 1})
                        : conv2d(a, wt, bs, Conv2dParams{1, 1, 1});
    };
    const std::string what = std::to_string(inputs) + " -> " + std::to_string(outputs) +
                             (transposed ? " transposed" : "");
    const Gradients own = run(ConvEngine::own, op, x, w, b, true);
    const Gradients onednn = run(ConvEngine::onednn, op, x, w, b, true);
    if (kernels::onednn::bf16_available()) {
      const ConvPrecisionScope precision(ConvPrecision::bf16);
      const Gradients bf16 = run(ConvEngine::own, op, x, w, b, true);
      EXPECT_NE(bf16.out, own.out) << what << ": in bf16";
      EXPECT_NE(bf16.x, own.x) << what << ": in bf16";
      EXPECT_NE(bf16.weight, own.weight) << what << ": in bf16";
    }
    return std::make_pair(own, onednn);
  };
  {  // a head (3x3 16 -> 4): every pass own; 8 outputs on oneDNN
    const auto [own, onednn] = layer(16, 4, false);
    EXPECT_EQ(onednn.out, own.out);
    EXPECT_EQ(onednn.x, own.x);
    EXPECT_EQ(onednn.weight, own.weight);
    EXPECT_EQ(onednn.bias, own.bias);
    const auto [own8, onednn8] = layer(16, 8, false);
    EXPECT_NE(onednn8.out, own8.out) << "16 -> 8 on oneDNN";
    EXPECT_NE(onednn8.x, own8.x) << "16 -> 8 on oneDNN";
    EXPECT_NE(onednn8.weight, own8.weight) << "16 -> 8 on oneDNN";
  }
  {  // reading 3 channels: the input gradient own, the other passes on oneDNN; reading 8, all
    const auto [own, onednn] = layer(3, 16, false);
    EXPECT_EQ(onednn.x, own.x);
    EXPECT_NE(onednn.out, own.out) << "the forward from 3 channels on oneDNN";
    EXPECT_NE(onednn.weight, own.weight) << "the weight gradient from 3 channels on oneDNN";
    const auto [own8, onednn8] = layer(8, 16, false);
    EXPECT_NE(onednn8.x, own8.x) << "the input gradient to 8 channels on oneDNN";
  }
  {  // transposed to 3 channels: the forward (an input gradient's pass) own, its input gradient
     // (a forward) on oneDNN; to 8, the forward too
    const auto [own, onednn] = layer(16, 3, true);
    EXPECT_EQ(onednn.out, own.out);
    EXPECT_NE(onednn.x, own.x) << "the transposed input gradient (a forward) on oneDNN";
    const auto [own8, onednn8] = layer(16, 8, true);
    EXPECT_NE(onednn8.out, own8.out) << "the transposed forward to 8 channels on oneDNN";
  }
  set_conv_engine(before);
}

namespace {
struct Chain {
  bool twinned = false;  // the activation between the layers was a twin
  std::vector<float> out, x, weight1, bias1, weight2;
};

// Two conv2d layers joined by a ReLU and `between` (max pooling, resizing or nothing),
// on oneDNN, forward and backward; with `through_plain` the activation is multiplied by 1 before
// the second layer, which reads it plain.
Chain run_chain(const Tensor& x, const Tensor& w1, const Tensor& b1, const Tensor& w2,
                const std::function<Tensor(const Tensor&)>& between, bool through_plain) {
  Tensor xl = x.clone().set_requires_grad(true), w1l = w1.clone().set_requires_grad(true),
         b1l = b1.clone().set_requires_grad(true), w2l = w2.clone().set_requires_grad(true);
  Tensor h = between(relu(conv2d(xl, w1l, b1l, Conv2dParams{1, 1, 1})));
  Chain c;
  c.twinned = layout::twin_of(h) != nullptr;
  if (through_plain) h = mul(h, 1.0f);
  const Tensor out = conv2d(h, w2l, Tensor(), Conv2dParams{1, 2, 2});
  Generator gen(7);
  out.backward(Tensor::uniform(out.shape(), -1.0f, 1.0f, gen));
  c.out = out.to_vector();
  c.x = xl.grad().to_vector();
  c.weight1 = w1l.grad().to_vector();
  c.bias1 = b1l.grad().to_vector();
  c.weight2 = w2l.grad().to_vector();
  return c;
}
}  // namespace

// An activation passed from one oneDNN convolution through a ReLU, and a 2x2 max pooling or a
// bilinear resize as GGCNN2's, a residual sum or a transposed convolution with bias as the
// VQ-VAE's, to the next stays in oneDNN's layout (layout_twin.hpp), forward and backward: the same
// bits as the same layers with the activation read plain before the second, in fp32 and in bf16.
TEST(ConvOneDnn, ActivationsPassBetweenLayersInTheirPrimitivesLayout) {
  const ConvEngine before = conv_engine();
  set_conv_engine(ConvEngine::onednn);
  Generator gen(35);
  // 8 channels: half of a 16-channel block is padding, which must stay zero.
  for (const std::int64_t channels : {16, 8}) {
    const Tensor x = Tensor::uniform({2, channels, 15, 13}, -1.0f, 1.0f, gen);
    const Tensor w1 = Tensor::uniform({channels, channels, 3, 3}, -0.3f, 0.3f, gen);
    const Tensor b1 = Tensor::uniform({channels}, -0.3f, 0.3f, gen);
    const Tensor w2 = Tensor::uniform({channels, channels, 3, 3}, -0.3f, 0.3f, gen);
    const Tensor wt = Tensor::uniform({channels, channels, 3, 3}, -0.3f, 0.3f, gen);
    const Tensor bt = Tensor::uniform({channels}, -0.3f, 0.3f, gen);
    const std::vector<std::pair<std::string, std::function<Tensor(const Tensor&)>>> between = {
        {"ReLU", [](const Tensor& t) { return t; }},
        {"ReLU, max pool", [](const Tensor& t) { return max_pool2d(t); }},
        {"ReLU, resize", [](const Tensor& t) { return upsample_bilinear2d(t, 2.0, true); }},
        {"ReLU, residual sum", [](const Tensor& t) { return add(t, relu(t)); }},
        {"ReLU, transposed with bias", [&](const Tensor& t) {
           return conv_transpose2d(t, wt, bt, ConvTranspose2dParams{2, 1, 1, 1});
         }}};
    for (const bool bf16 : {false, true}) {
      if (bf16 && !kernels::onednn::bf16_available()) continue;
      const ConvPrecisionScope precision(bf16 ? ConvPrecision::bf16 : ConvPrecision::fp32);
      for (const auto& [name, op] : between) {
        const Chain twinned = run_chain(x, w1, b1, w2, op, false);
        const Chain plain = run_chain(x, w1, b1, w2, op, true);
        const std::string where =
            std::to_string(channels) + " channels, " + name + (bf16 ? " in bf16" : " in fp32");
        if (!twinned.twinned) {
          set_conv_engine(before);
          GTEST_SKIP() << "oneDNN runs these layers in the plain layout on this CPU: nothing to "
                          "pass";
        }
        EXPECT_EQ(twinned.out, plain.out) << where;
        EXPECT_EQ(twinned.x, plain.x) << where;
        EXPECT_EQ(twinned.weight1, plain.weight1) << where;
        EXPECT_EQ(twinned.bias1, plain.bias1) << where;
        EXPECT_EQ(twinned.weight2, plain.weight2) << where;
      }
    }
  }
  set_conv_engine(before);
}

TEST(ConvOneDnn, IsChosenOnlyByTheEnvironmentOrTheCall) {
  const char* env = std::getenv("VQG_CONV_ENGINE");
  const std::string name = env != nullptr ? env : "";
  EXPECT_EQ(conv_engine(), name == "onednn" ? ConvEngine::onednn : ConvEngine::own);
}
}  // namespace vqgrasp
