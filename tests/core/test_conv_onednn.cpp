// The oneDNN convolution engine against the naive reference kernels on random geometries (values,
// input, weight and bias gradients; conv2d's strides, paddings and dilations and
// conv_transpose2d's output_padding), at one thread and at two; and conv2d / conv_transpose2d on
// oneDNN against the own engine through the public ops and autograd.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "conv_geometries.hpp"
#include "core/conv_kernels.hpp"
#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/core/random.hpp"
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

TEST(ConvOneDnn, OpsAgreeWithTheOwnEngine) {
  const ConvEngine before = conv_engine();
  Generator gen(31);
  const Tensor x = Tensor::uniform({2, 5, 17, 13}, -1.0f, 1.0f, gen);
  const Tensor w = Tensor::uniform({7, 5, 3, 4}, -1.0f, 1.0f, gen);
  const Tensor b = Tensor::uniform({7}, -1.0f, 1.0f, gen);
  for (const Conv2dParams p : {Conv2dParams{1, 1, 1}, Conv2dParams{2, 3, 2}, Conv2dParams{3, 0, 1}})
    expect_engines_agree(
        [p](const Tensor& a, const Tensor& wt, const Tensor& bs) { return conv2d(a, wt, bs, p); },
        x, w, b, "conv2d stride " + std::to_string(p.stride));
  const Tensor wt = Tensor::uniform({5, 6, 4, 3}, -1.0f, 1.0f, gen);
  const Tensor bt = Tensor::uniform({6}, -1.0f, 1.0f, gen);
  // The last: an output_padding oneDNN cannot describe, left to the own kernels.
  for (const ConvTranspose2dParams p :
       {ConvTranspose2dParams{2, 1, 1, 1}, ConvTranspose2dParams{3, 2, 2, 2},
        ConvTranspose2dParams{2, 0, 1, 3}, ConvTranspose2dParams{1, 0, 2, 3}})
    expect_engines_agree([p](const Tensor& a, const Tensor& wk,
                             const Tensor& bs) { return conv_transpose2d(a, wk, bs, p); },
                         x, wt, bt, "conv_transpose2d stride " + std::to_string(p.stride));
  set_conv_engine(before);
}

TEST(ConvOneDnn, IsChosenOnlyByTheEnvironmentOrTheCall) {
  const char* env = std::getenv("VQG_CONV_ENGINE");
  const std::string name = env != nullptr ? env : "";
  EXPECT_EQ(conv_engine(), name == "onednn" ? ConvEngine::onednn : ConvEngine::own);
}
}  // namespace vqgrasp
