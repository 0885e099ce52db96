// Layers: output shapes, agreement with the core ops, and gradients by gradcheck.
#include <gtest/gtest.h>

#include "vqgrasp/core/gradcheck.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"
#include "vqgrasp/nn/max_pool2d.hpp"
#include "vqgrasp/nn/relu.hpp"
#include "vqgrasp/nn/residual_block.hpp"
#include "vqgrasp/nn/sequential.hpp"
#include "vqgrasp/nn/upsampling_bilinear2d.hpp"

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

}  // namespace
}  // namespace vqgrasp::nn
