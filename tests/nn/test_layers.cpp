// Layers: output shapes, agreement with the core ops, and gradients by gradcheck.
#include <gtest/gtest.h>

#include "vqgrasp/core/gradcheck.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/batch_norm2d.hpp"
#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"
#include "vqgrasp/nn/dropout.hpp"
#include "vqgrasp/nn/max_pool2d.hpp"
#include "vqgrasp/nn/relu.hpp"
#include "vqgrasp/nn/residual_block.hpp"
#include "vqgrasp/nn/sequential.hpp"
#include "vqgrasp/nn/upsampling_bilinear2d.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {
namespace {

// Checks the gradients of the layer's output with respect to its input and all parameters.
// At most 48 elements per tensor keep the test fast; they are spread over the whole tensor.
void expect_layer_gradients(Layer& layer, const Tensor& x, GradcheckOptions options = {}) {
  options.max_elements_per_input = 48;
  std::vector<Tensor> inputs = {x};
  for (const Tensor& p : layer.parameters()) inputs.push_back(p);
  const GradcheckResult r =
      gradcheck([&](const std::vector<Tensor>& in) { return layer(in[0]); }, inputs, options);
  EXPECT_TRUE(r.ok) << layer.type_name() << ": " << r.report;
  EXPECT_GT(r.checked, 0);
}

Tensor input(const Shape& shape, std::uint64_t seed) {
  Generator gen(seed);
  return Tensor::uniform(shape, -1, 1, gen, true);
}

TEST(Layers, Conv2dShapesAndGradients) {
  Generator gen(1);
  Conv2d conv(Conv2dOptions(2, 3, 3).with_stride(2).with_padding(2).with_dilation(2), gen);
  const Tensor x = input({2, 2, 7, 7}, 2);
  EXPECT_EQ(conv(x).shape(), (Shape{2, 3, 4, 4}));
  expect_layer_gradients(conv, x);
  Conv2d no_bias(Conv2dOptions(2, 3, 1).with_bias(false), gen);
  EXPECT_EQ(no_bias.parameters().size(), 1u);
}

TEST(Layers, ConvTranspose2dShapesAndGradients) {
  Generator gen(3);
  ConvTranspose2d conv(
      ConvTranspose2dOptions(2, 3, 3).with_stride(2).with_padding(1).with_output_padding(1), gen);
  const Tensor x = input({1, 2, 4, 5}, 4);
  EXPECT_EQ(conv(x).shape(), (Shape{1, 3, 8, 10}));
  EXPECT_EQ(conv.weight().shape(), (Shape{2, 3, 3, 3}));
  expect_layer_gradients(conv, x);
}

TEST(Layers, PoolUpsampleReluGradients) {
  MaxPool2d pool;
  UpsamplingBilinear2d up(2.0);
  ReLU relu_layer;
  const Tensor x = input({1, 2, 6, 6}, 5);
  EXPECT_EQ(pool(x).shape(), (Shape{1, 2, 3, 3}));
  EXPECT_EQ(up(x).shape(), (Shape{1, 2, 12, 12}));
  expect_layer_gradients(pool, x);
  expect_layer_gradients(up, x);
  expect_layer_gradients(relu_layer, x);
}

TEST(Layers, SequentialChainsInOrder) {
  Generator gen(6);
  Sequential seq;
  auto conv = std::make_shared<Conv2d>(Conv2dOptions(2, 2, 3).with_padding(1), gen);
  seq.push_back(conv).push_back(std::make_shared<ReLU>());
  const Tensor x = input({1, 2, 4, 4}, 7);
  EXPECT_EQ(seq(x).to_vector(), relu((*conv)(x)).to_vector());
  EXPECT_EQ(seq.named_parameters()[0].first, "0.weight");
  expect_layer_gradients(seq, x);
}

TEST(Layers, ResidualBlockAddsItsInput) {
  Generator gen(8);
  ResidualBlock block(ResidualBlockOptions{4, 2}, gen);
  const Tensor x = input({1, 4, 5, 5}, 9);
  EXPECT_EQ(block(x).shape(), x.shape());
  EXPECT_EQ(block.parameter_count(), 4 * 2 * 9 + 2 * 4);
  // With the second conv zeroed the block is the identity.
  Tensor w2 = block.submodule("conv2").parameters()[0];
  for (std::int64_t i = 0; i < w2.numel(); ++i) w2.data()[i] = 0;
  EXPECT_EQ(block(x).to_vector(), x.to_vector());
  Generator again(10);
  block.reset_parameters(again);
  // Two ReLUs: a smaller step keeps central differences from straddling a kink unnoticed.
  GradcheckOptions small_step;
  small_step.step = 2e-3;
  expect_layer_gradients(block, x, small_step);
}

TEST(Layers, BatchNorm2dStatisticsByMode) {
  BatchNorm2d bn(BatchNorm2dOptions(3));
  const auto state = bn.state();
  ASSERT_EQ(state.size(), 5u);
  const char* names[] = {"weight", "bias", "running_mean", "running_var", "num_batches_tracked"};
  for (std::size_t i = 0; i < state.size(); ++i) EXPECT_EQ(state[i].first, names[i]);
  Tensor x = input({4, 3, 5, 6}, 11);
  // Shift channel 1 so the batch's statistics differ from the initial running ones.
  for (std::int64_t n = 0; n < 4; ++n)
    for (std::int64_t i = 0; i < 30; ++i)
      x.data()[(n * 3 + 1) * 30 + i] = 3.0f + 2.0f * x.data()[(n * 3 + 1) * 30 + i];
  // Training: every channel of the output has mean 0 and (biased) variance 1.
  const Tensor y = bn(x);
  for (std::int64_t c = 0; c < 3; ++c) {
    double s = 0, s2 = 0;
    for (std::int64_t n = 0; n < 4; ++n)
      for (std::int64_t i = 0; i < 30; ++i) {
        const double v = y.data()[(n * 3 + c) * 30 + i];
        s += v;
        s2 += v * v;
      }
    EXPECT_NEAR(s / 120, 0.0, 1e-6);
    EXPECT_NEAR(s2 / 120, 1.0, 1e-4);
  }
  const Tensor running_mean = bn.state()[2].second;
  EXPECT_NEAR(running_mean.data()[1], 0.1 * 3.0, 0.1);  // moved a tenth of the way
  EXPECT_EQ(bn.state()[4].second.item(), 1.0f);
  // Evaluation: the running statistics, untouched.
  const std::vector<float> before = running_mean.to_vector();
  bn.eval();
  const std::vector<float> evaluated = bn(x).to_vector();
  EXPECT_NE(evaluated, y.to_vector());
  EXPECT_EQ(running_mean.to_vector(), before);
  EXPECT_EQ(bn.state()[4].second.item(), 1.0f);
  // Frozen in training: a fixed function, the same as evaluation.
  bn.train();
  bn.set_frozen(true);
  EXPECT_EQ(bn(x).to_vector(), evaluated);
  EXPECT_EQ(running_mean.to_vector(), before);
  bn.set_frozen(false);
  // Gradients with respect to the input, weight and bias, with both kinds of statistics.
  expect_layer_gradients(bn, x);
  bn.eval();
  expect_layer_gradients(bn, x);
}

TEST(Layers, DropoutZeroesItsShareAndScalesTheRest) {
  Generator gen(12);
  Dropout drop(0.3f, gen);
  const Tensor x = Tensor::ones({100, 100});
  const std::vector<float> y = drop(x).to_vector();
  std::int64_t zeros = 0;
  for (float v : y) {
    if (v == 0.0f)
      ++zeros;
    else
      EXPECT_FLOAT_EQ(v, 1.0f / 0.7f);
  }
  // 10,000 draws: the share of zeros is 0.3 within 4.4 standard deviations (0.02).
  EXPECT_NEAR(static_cast<double>(zeros) / 10000.0, 0.3, 0.02);
  // Another call draws another mask.
  EXPECT_NE(drop(x).to_vector(), y);
  drop.eval();
  EXPECT_EQ(drop(x).to_vector(), x.to_vector());
  drop.train();
  drop.set_frozen(true);
  EXPECT_EQ(drop(x).to_vector(), x.to_vector());
  EXPECT_THROW(Dropout(1.5f, gen), ValueError);
}

}  // namespace
}  // namespace vqgrasp::nn
