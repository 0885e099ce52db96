// Initialisation: PyTorch's bounds (kaiming_uniform a = sqrt 5, bias, xavier) and fan rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"
#include "vqgrasp/nn/init.hpp"

namespace vqgrasp::nn {
namespace {

// The largest |value| must be below the bound but close to it (the draws fill the interval).
void expect_fills_bound(const Tensor& t, double bound) {
  const std::vector<float> v = t.to_vector();
  float largest = 0;
  for (float x : v) largest = std::max(largest, std::abs(x));
  EXPECT_LE(largest, bound * (1 + 1e-6));
  EXPECT_GT(largest, bound * 0.95);
}

TEST(Init, FansFollowPyTorch) {
  const init::Fans f = init::compute_fans({16, 3, 11, 11});
  EXPECT_EQ(f.fan_in, 3 * 121);
  EXPECT_EQ(f.fan_out, 16 * 121);
}

TEST(Init, Conv2dDefaultIsUniformOneOverSqrtFanIn) {
  Generator gen(1);
  Conv2d conv(Conv2dOptions(8, 32, 3), gen);
  expect_fills_bound(conv.weight(), 1.0 / std::sqrt(72.0));
  expect_fills_bound(conv.bias(), 1.0 / std::sqrt(72.0));
}

TEST(Init, ConvTransposeFanInCountsOutputChannels) {
  Generator gen(2);
  ConvTranspose2d conv(ConvTranspose2dOptions(64, 4, 4), gen);  // weight [64, 4, 4, 4]
  expect_fills_bound(conv.weight(), 1.0 / std::sqrt(4.0 * 16));
  for (float b : conv.bias().to_vector()) EXPECT_LE(std::abs(b), 1.0 / std::sqrt(4.0 * 16));
}

TEST(Init, XavierUniformBound) {
  Generator gen(3);
  Conv2d conv(Conv2dOptions(16, 32, 5).with_init(WeightInit::kXavierUniform), gen);
  expect_fills_bound(conv.weight(), std::sqrt(6.0 / (16 * 25 + 32 * 25)));
  expect_fills_bound(conv.bias(), 1.0 / std::sqrt(16.0 * 25));
}

TEST(Init, KaimingUniformMeanAndVariance) {
  Generator gen(4);
  Tensor w = Tensor::zeros({256, 64, 3, 3});
  init::kaiming_uniform(w, gen, 0.0);  // bound sqrt(6 / fan_in)
  double mean = 0, square = 0;
  for (float x : w.to_vector()) mean += x, square += double(x) * x;
  mean /= w.numel();
  square /= w.numel();
  EXPECT_NEAR(mean, 0.0, 1e-3);
  EXPECT_NEAR(square, 2.0 / (64 * 9), 2e-5);  // var of U(-b, b) is b^2 / 3 = 2 / fan_in
}

}  // namespace
}  // namespace vqgrasp::nn
