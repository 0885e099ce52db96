// gradcheck of every differentiable op with respect to every input, including broadcasting,
// odd sizes, stride > 1, dilation > 1, output_padding > 0, both align_corners and both kinds of
// batch-norm statistics.
// Float32 throughout: see gradcheck.hpp for why a 1e-2 step with rtol 1e-2 / atol 1e-3 is sound.
#include <gtest/gtest.h>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/gradcheck.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"

namespace vqgrasp {
namespace {
Tensor leaf(const Shape& shape, Generator& gen, float low = -1.0f, float high = 1.0f) {
  return Tensor::uniform(shape, low, high, gen, true);
}

void expect_gradients(const TensorFunction& f, const std::vector<Tensor>& inputs,
                      GradcheckOptions options = {}) {
  const GradcheckResult r = gradcheck(f, inputs, options);
  EXPECT_TRUE(r.ok) << r.report;
  EXPECT_GT(r.checked, 0);
  // Kinks are rare with random inputs; many skips would mean the check proved nothing.
  EXPECT_LE(r.skipped_kinks, r.checked / 10) << "skipped " << r.skipped_kinks;
}
}  // namespace

TEST(Gradcheck, BinaryOpsWithBroadcasting) {
  Generator gen(1);
  const std::vector<std::pair<Shape, Shape>> shapes = {
      {{2, 3}, {2, 3}}, {{2, 3, 4, 5}, {1, 3, 1, 1}}, {{3, 4}, {}}, {{3, 1, 5}, {4, 1}}};
  for (const auto& [sa, sb] : shapes) {
    Tensor a = leaf(sa, gen), b = leaf(sb, gen);
    Tensor positive = leaf(sb, gen, 0.5f, 2.0f);
    expect_gradients([](const auto& in) { return add(in[0], in[1]); }, {a, b});
    expect_gradients([](const auto& in) { return sub(in[0], in[1]); }, {a, b});
    expect_gradients([](const auto& in) { return mul(in[0], in[1]); }, {a, b});
    expect_gradients([](const auto& in) { return div(in[0], in[1]); }, {a, positive});
  }
}

TEST(Gradcheck, UnaryOps) {
  Generator gen(2);
  Tensor x = leaf({3, 5, 7}, gen);
  Tensor positive = leaf({3, 5, 7}, gen, 0.5f, 2.0f);
  expect_gradients([](const auto& in) { return neg(in[0]); }, {x});
  expect_gradients([](const auto& in) { return relu(in[0]); }, {x});
  expect_gradients([](const auto& in) { return sigmoid(in[0]); }, {x});
  expect_gradients([](const auto& in) { return tanh(in[0]); }, {x});
  expect_gradients([](const auto& in) { return exp(in[0]); }, {x});
  expect_gradients([](const auto& in) { return log(in[0]); }, {positive});
  expect_gradients([](const auto& in) { return square(in[0]); }, {x});
  expect_gradients([](const auto& in) { return pow(in[0], 1.5f); }, {positive});
  expect_gradients([](const auto& in) { return add(mul(in[0], 2.5f), 1.0f); }, {x});
}

TEST(Gradcheck, Reductions) {
  Generator gen(3);
  Tensor x = leaf({2, 3, 4}, gen);
  expect_gradients([](const auto& in) { return sum(in[0]); }, {x});
  expect_gradients([](const auto& in) { return mean(in[0]); }, {x});
  expect_gradients([](const auto& in) { return sum(in[0], {0, 2}); }, {x});
  expect_gradients([](const auto& in) { return mean(in[0], {1}, true); }, {x});
  expect_gradients([](const auto& in) { return sum_to(in[0], {3, 1}); }, {x});
}

TEST(Gradcheck, ShapeOpsIndexAndMatmul) {
  Generator gen(4);
  Tensor x = leaf({2, 3, 4}, gen), y = leaf({2, 2, 4}, gen);
  expect_gradients([](const auto& in) { return reshape(in[0], {4, -1}); }, {x});
  expect_gradients([](const auto& in) { return permute(in[0], {2, 0, 1}); }, {x});
  expect_gradients([](const auto& in) { return concat({in[0], in[1]}, 1); }, {x, y});
  expect_gradients([](const auto& in) { return narrow(in[0], 1, 1, 2); }, {x});
  expect_gradients([](const auto& in) { return narrow(in[0], -1, 3, 1); }, {x});
  expect_gradients([](const auto& in) { return zero_pad(in[0], 1, 2, 1); }, {x});
  expect_gradients([](const auto& in) { return zero_pad(in[0], -1, 0, 3); }, {x});
  Tensor rows = leaf({5, 3}, gen);
  const Tensor index = Tensor::from_vector({4}, {4, 0, 4, 2});
  expect_gradients([index](const auto& in) { return index_select(in[0], 0, index); }, {rows});
  expect_gradients([index](const auto& in) { return index_select(in[0], 1, index); },
                   {leaf({2, 5, 3}, gen)});
  Tensor a = leaf({3, 4}, gen), b = leaf({4, 5}, gen);
  expect_gradients([](const auto& in) { return matmul(in[0], in[1]); }, {a, b});
  expect_gradients([](const auto& in) { return transpose(in[0]); }, {a});
}

TEST(Gradcheck, Conv2dAllInputs) {
  Generator gen(5);
  struct Case {
    Shape x, w;
    Conv2dParams options;
  };
  const std::vector<Case> cases = {
      {{2, 3, 7, 6}, {4, 3, 3, 3}, {1, 1, 1}},
      {{1, 2, 9, 8}, {3, 2, 3, 3}, {2, 1, 1}},
      {{1, 2, 11, 9}, {2, 2, 3, 3}, {1, 2, 2}},
      {{2, 1, 10, 13}, {2, 1, 5, 5}, {3, 4, 2}},
      {{1, 3, 6, 5}, {2, 3, 2, 2}, {1, 0, 1}},
      {{3, 2, 5, 5}, {2, 2, 1, 1}, {1, 0, 1}},
      // 8 output channels or more: the layers the oneDNN engine takes (core.onednn_conv_engine).
      {{1, 3, 6, 5}, {8, 3, 3, 3}, {1, 1, 1}},
      {{2, 8, 7, 6}, {8, 8, 3, 3}, {2, 2, 2}},
  };
  for (const Case& c : cases) {
    Tensor x = leaf(c.x, gen), w = leaf(c.w, gen), b = leaf({c.w[0]}, gen);
    const Conv2dParams o = c.options;
    expect_gradients([o](const auto& in) { return conv2d(in[0], in[1], in[2], o); }, {x, w, b});
  }
}

TEST(Gradcheck, ConvTranspose2dAllInputs) {
  Generator gen(6);
  struct Case {
    Shape x, w;
    ConvTranspose2dParams options;
  };
  const std::vector<Case> cases = {
      {{2, 3, 4, 5}, {3, 2, 3, 3}, {2, 1, 1, 1}},
      {{1, 2, 3, 3}, {2, 3, 5, 5}, {2, 2, 1, 1}},
      {{1, 2, 3, 4}, {2, 2, 9, 9}, {3, 3, 1, 1}},
      {{1, 2, 4, 3}, {2, 2, 3, 3}, {2, 2, 1, 2}},
      {{3, 2, 4, 4}, {2, 2, 4, 4}, {2, 1, 0, 1}},
      // 8 input channels (the columns side): taken by the oneDNN engine.
      {{1, 8, 3, 3}, {8, 2, 3, 3}, {2, 1, 1, 1}},
  };
  for (const Case& c : cases) {
    Tensor x = leaf(c.x, gen), w = leaf(c.w, gen), b = leaf({c.w[1]}, gen);
    const ConvTranspose2dParams o = c.options;
    expect_gradients([o](const auto& in) { return conv_transpose2d(in[0], in[1], in[2], o); },
                     {x, w, b});
  }
}

TEST(Gradcheck, PoolingAndResampling) {
  Generator gen(7);
  Tensor x = leaf({2, 3, 9, 8}, gen);
  expect_gradients([](const auto& in) { return max_pool2d(in[0]); }, {x});
  expect_gradients([](const auto& in) { return max_pool2d(in[0], {3, 2, 1, 1}); }, {x});
  expect_gradients([](const auto& in) { return max_pool2d(in[0], {2, 1, 0, 2}); }, {x});
  for (bool align : {true, false}) {
    expect_gradients([align](const auto& in) { return upsample_bilinear2d(in[0], 2.0, align); },
                     {x});
    expect_gradients([align](const auto& in) { return upsample_bilinear2d(in[0], 5, 13, align); },
                     {x});
  }
}

TEST(Gradcheck, LossesBothArguments) {
  Generator gen(8);
  Tensor a = leaf({3, 4, 5}, gen, -3.0f, 3.0f), b = leaf({3, 4, 5}, gen);
  expect_gradients([](const auto& in) { return mse_loss(in[0], in[1]); }, {a, b});
  expect_gradients([](const auto& in) { return smooth_l1_loss(in[0], in[1]); }, {a, b});
  expect_gradients([](const auto& in) { return smooth_l1_loss(in[0], in[1], 0.5f); }, {a, b});
}

TEST(Gradcheck, BatchNormBothStatisticsAllInputs) {
  Generator gen(11);
  Tensor x = leaf({2, 3, 3, 4}, gen), w = leaf({3}, gen, 0.5f, 2.0f), b = leaf({3}, gen);
  const Tensor running_mean = Tensor::uniform({3}, -0.5f, 0.5f, gen);
  const Tensor running_var = Tensor::uniform({3}, 0.5f, 2.0f, gen);
  for (const bool batch : {true, false}) {
    BatchNormOptions o;
    o.batch_statistics = batch;
    o.update_running = false;  // the same function at every evaluation
    expect_gradients(
        [&](const auto& in) {
          return batch_norm2d(in[0], in[1], in[2], running_mean, running_var, o);
        },
        {x, w, b});
  }
}

TEST(Gradcheck, DropoutThroughItsMask) {
  Generator gen(12);
  Tensor x = leaf({4, 5, 6}, gen);
  // A fresh generator of the same seed at every evaluation: the same mask each time.
  expect_gradients(
      [](const auto& in) {
        Generator masks(99);
        return dropout(in[0], 0.3f, masks);
      },
      {x});
}

TEST(Gradcheck, DetectsAWrongGradient) {
  // An op whose backward is deliberately off by a factor of 2 must fail the check.
  Generator gen(9);
  Tensor x = leaf({4}, gen);
  auto wrong = [](const std::vector<Tensor>& in) {
    Tensor out = in[0].clone();
    return autograd::record(out, "wrong_identity", {in[0]}, [](const Tensor& g, const auto&) {
      return std::vector<Tensor>{mul(g, 2.0f)};
    });
  };
  EXPECT_FALSE(gradcheck(wrong, {x}).ok);
}

}  // namespace vqgrasp
