// The autodiff tape: fan-out accumulation, no-grad scope (and an op that skips its tape work
// there), detach, frozen leaves, explicit gradients for non-scalars, and the error for an op
// without a backward; a backward pass frees the graph's saved tensors as it goes, and a second
// pass through a walked graph is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

TEST(Autograd, FanOutAccumulates) {
  Tensor x = Tensor::from_vector({2}, {3, -2}, true);
  Tensor y = sum(add(mul(x, x), mul(x, 3.0f)));  // d/dx = 2x + 3
  y.backward();
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{9, -1}));
  sum(x).backward();  // gradients accumulate across backward calls
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{10, 0}));
  x.zero_grad();
  EXPECT_FALSE(x.grad().defined());
}

TEST(Autograd, NoGradScopeRecordsNothing) {
  Tensor x = Tensor::ones({2}, true);
  {
    autograd::NoGradGuard guard;
    EXPECT_FALSE(autograd::grad_enabled());
    Tensor y = mul(x, 2.0f);
    EXPECT_FALSE(y.requires_grad());
    EXPECT_TRUE(y.is_leaf());
  }
  EXPECT_TRUE(autograd::grad_enabled());
  EXPECT_TRUE(mul(x, 2.0f).requires_grad());
}

// PyTorch's rule for the winner of a window, which the backward routes the gradient to: the
// first of equal maxima, and a NaN wins and is replaced by a later NaN.
TEST(Autograd, MaxPoolGradientGoesToTheFirstTieAndTheLastNaN) {
  const float nan = std::nanf("");
  Tensor x = Tensor::from_vector({1, 1, 2, 4}, {1, 3, nan, 5, 3, 2, nan, 0}, true);
  const Tensor y = max_pool2d(x);
  const std::vector<float> values = y.to_vector();
  EXPECT_EQ(values[0], 3.0f);
  EXPECT_TRUE(std::isnan(values[1]));
  sum(y).backward();
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{0, 1, 0, 0, 0, 0, 1, 0}));
}

// Without a gradient to come (NoGradGuard, or an input that needs none) max_pool2d keeps no
// winning indices: its values must be those of the tracked forward, NaN windows included.
TEST(Autograd, MaxPoolWithoutAGradientGivesTheTrackedValues) {
  Generator gen(8);
  Tensor x = Tensor::uniform({2, 3, 9, 8}, -1.0f, 1.0f, gen, true);
  x.data()[5] = std::nanf("");
  for (const MaxPool2dOptions& o : {MaxPool2dOptions{}, MaxPool2dOptions{3, 2, 1, 1}}) {
    const std::vector<float> tracked = max_pool2d(x, o).to_vector();
    std::vector<float> untracked;
    {
      autograd::NoGradGuard no_grad;
      const Tensor y = max_pool2d(x, o);
      EXPECT_FALSE(y.requires_grad());
      untracked = y.to_vector();
    }
    const std::vector<float> plain = max_pool2d(x.detach(), o).to_vector();
    ASSERT_EQ(tracked.size(), untracked.size());
    int nan_windows = 0;
    for (std::size_t i = 0; i < tracked.size(); ++i) {
      if (std::isnan(tracked[i])) {
        ++nan_windows;
        EXPECT_TRUE(std::isnan(untracked[i]) && std::isnan(plain[i])) << i;
      } else {
        EXPECT_EQ(tracked[i], untracked[i]) << i;
        EXPECT_EQ(tracked[i], plain[i]) << i;
      }
    }
    EXPECT_GE(nan_windows, 1);
  }
}

TEST(Autograd, DetachAndFrozenStopGradients) {
  Tensor w = Tensor::ones({2}, true);
  Tensor frozen = Tensor::ones({2}, true);
  frozen.set_requires_grad(false);
  Tensor y = sum(add(mul(w, frozen), mul(w.detach(), 5.0f)));
  y.backward();
  EXPECT_EQ(w.grad().to_vector(), (std::vector<float>{1, 1}));
  EXPECT_FALSE(frozen.grad().defined());
}

TEST(Autograd, NonScalarNeedsExplicitGradient) {
  Tensor x = Tensor::from_vector({3}, {1, 2, 3}, true);
  Tensor y = mul(x, x);
  EXPECT_THROW(y.backward(), ShapeError);
  y.backward(Tensor::from_vector({3}, {1, 0, 2}));
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{2, 0, 12}));
  EXPECT_THROW(y.backward(Tensor::ones({2})), ShapeError);
}

TEST(Autograd, MissingBackwardNamesTheOp) {
  Tensor x = Tensor::ones({2}, true);
  Tensor y = autograd::record(x.clone(), "mystery_op", {x}, nullptr);
  try {
    sum(y).backward();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mystery_op"), std::string::npos) << e.what();
  }
}

TEST(Autograd, BackwardFreesIntermediatesItNoLongerNeeds) {
  Tensor x = Tensor::from_vector({3}, {1, 2, 3}, true);
  Tensor y = sum(mul(exp(x), 2.0f));
  // The product is held by the graph alone, as the input of sum's node.
  const std::weak_ptr<TensorImpl> intermediate = y.impl()->grad_fn->inputs.at(0);
  ASSERT_FALSE(intermediate.expired());
  y.backward();
  EXPECT_TRUE(intermediate.expired());  // gone although y (the graph's root) is still alive
  EXPECT_NEAR(x.grad().to_vector()[2], 2 * std::exp(3.0f), 1e-4);
}

TEST(Autograd, ASecondBackwardThroughAWalkedGraphNamesTheOp) {
  Tensor x = Tensor::from_vector({2}, {1, 2}, true);
  Tensor y = sum(mul(x, x));
  y.backward();
  try {
    y.backward();
    FAIL() << "a second backward through the same graph was allowed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already walked"), std::string::npos) << e.what();
  }
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{2, 4}));  // the first pass only
}

TEST(Autograd, OnlyLeavesChangeRequiresGrad) {
  Tensor x = Tensor::ones({2}, true);
  Tensor y = mul(x, 2.0f);
  EXPECT_EQ(y.op_name(), "mul");
  EXPECT_THROW(y.set_requires_grad(false), Error);
  EXPECT_THROW(sum(Tensor::ones({2})).backward(), Error);  // nothing requires grad
}

TEST(Autograd, StraightThroughEstimator) {
  // z + (q - z).detach(): forward gives q, gradient flows to z unchanged (what VQ uses).
  Tensor z = Tensor::from_vector({2}, {0.2f, 0.7f}, true);
  Tensor q = Tensor::from_vector({2}, {0.0f, 1.0f});
  Tensor st = add(z, sub(q, z).detach());
  EXPECT_EQ(st.to_vector(), q.to_vector());
  sum(mul(st, 3.0f)).backward();
  EXPECT_EQ(z.grad().to_vector(), (std::vector<float>{3, 3}));
}

}  // namespace vqgrasp

namespace vqgrasp {

TEST(Autograd, UndefinedOptionalInputsAreSkipped) {
  // conv2d without a bias records an undefined input; backward must route around it.
  Tensor x = Tensor::ones({1, 1, 4, 4}, true);
  Tensor w = Tensor::ones({2, 1, 3, 3}, true);
  sum(conv2d(relu(x), w, Tensor())).backward();
  EXPECT_EQ(w.grad().shape(), (Shape{2, 1, 3, 3}));
  EXPECT_EQ(w.grad().data()[0], 4.0f);  // top-left tap sees the 2x2 output's 4 input pixels
  EXPECT_EQ(x.grad().data()[5], 8.0f);  // pixel (1, 1) lies in all 4 windows of both filters
}

}  // namespace vqgrasp
