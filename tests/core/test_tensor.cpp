// Tensor creation, access, shape errors, and the shape ops' forward results.
#include <gtest/gtest.h>

#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

TEST(Tensor, CreationAndAccess) {
  Tensor z = Tensor::zeros({2, 3});
  EXPECT_EQ(z.numel(), 6);
  EXPECT_EQ(z.dim(), 2);
  EXPECT_EQ(z.size(-1), 3);
  for (float v : z.to_vector()) EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(Tensor::full({4}, 2.5f).to_vector(), std::vector<float>(4, 2.5f));
  EXPECT_EQ(Tensor::scalar(3.0f).item(), 3.0f);
  EXPECT_EQ(Tensor::scalar(3.0f).dim(), 0);
  EXPECT_THROW(Tensor::from_vector({2, 2}, {1, 2, 3}), ShapeError);
  EXPECT_THROW(z.item(), ShapeError);
  EXPECT_THROW(Tensor().shape(), Error);
}

TEST(Tensor, EigenRoundTrip) {
  Eigen::MatrixXf m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  Tensor t = Tensor::from_eigen(m);
  EXPECT_EQ(t.to_vector(), (std::vector<float>{1, 2, 3, 4, 5, 6}));  // row-major
  EXPECT_TRUE(t.to_eigen().isApprox(m));
}

TEST(Tensor, DetachSharesStorageCloneDoesNot) {
  Tensor a = Tensor::ones({3}, true);
  Tensor d = a.detach();
  Tensor c = a.clone();
  d.data()[0] = 7.0f;
  EXPECT_EQ(a.data()[0], 7.0f);
  EXPECT_EQ(c.data()[0], 1.0f);
  EXPECT_FALSE(d.requires_grad());
}

TEST(Tensor, ShapeErrorsNameOpAndShapes) {
  try {
    add(Tensor::zeros({2, 3}), Tensor::zeros({4}));
    FAIL();
  } catch (const ShapeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("add"), std::string::npos) << m;
    EXPECT_NE(m.find("[2, 3]"), std::string::npos) << m;
    EXPECT_NE(m.find("[4]"), std::string::npos) << m;
  }
  try {
    conv2d(Tensor::zeros({1, 3, 8, 8}), Tensor::zeros({4, 2, 3, 3}), Tensor());
    FAIL();
  } catch (const ShapeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("conv2d"), std::string::npos) << m;
    EXPECT_NE(m.find("[1, 3, 8, 8]"), std::string::npos) << m;
    EXPECT_NE(m.find("[4, 2, 3, 3]"), std::string::npos) << m;
  }
  EXPECT_THROW(matmul(Tensor::zeros({2, 3}), Tensor::zeros({2, 3})), ShapeError);
  EXPECT_THROW(reshape(Tensor::zeros({2, 3}), {4, 2}), ShapeError);
}

TEST(Tensor, AnElementCountBeyondInt64IsAShapeError) {
  // 2^32 x 2^32 overflows a signed 64-bit product (undefined behaviour before it was checked).
  EXPECT_THROW(shape_numel({std::int64_t{1} << 32, std::int64_t{1} << 32}), ShapeError);
  EXPECT_EQ(shape_numel({std::int64_t{1} << 32, 0, std::int64_t{1} << 40}), 0);
  EXPECT_EQ(shape_numel({std::int64_t{1} << 31, 4}), std::int64_t{1} << 33);
}

TEST(Tensor, BroadcastingForward) {
  Tensor a = Tensor::from_vector({2, 2, 1, 2}, {1, 2, 3, 4, 5, 6, 7, 8});
  Tensor b = Tensor::from_vector({1, 2, 1, 1}, {10, 20});
  EXPECT_EQ(add(a, b).to_vector(), (std::vector<float>{11, 12, 23, 24, 15, 16, 27, 28}));
  EXPECT_EQ(mul(a, Tensor::scalar(2)).to_vector(),
            (std::vector<float>{2, 4, 6, 8, 10, 12, 14, 16}));
  EXPECT_EQ(broadcast_shapes({3, 1, 5}, {4, 1}, "x"), (Shape{3, 4, 5}));
}

TEST(Tensor, ReductionsForward) {
  Tensor a = Tensor::from_vector({2, 3}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(sum(a).item(), 21.0f);
  EXPECT_EQ(sum(a, {0}).to_vector(), (std::vector<float>{5, 7, 9}));
  EXPECT_EQ(sum(a, {1}, true).shape(), (Shape{2, 1}));
  EXPECT_EQ(mean(a, {-1}).to_vector(), (std::vector<float>{2, 5}));
  Tensor m = Tensor::from_vector({2, 3}, {3, 1, 1, 0, 5, -2});
  EXPECT_EQ(argmin(m, 1).to_vector(), (std::vector<float>{1, 2}));  // first of ties
  EXPECT_EQ(argmin(m, 0).to_vector(), (std::vector<float>{1, 0, 1}));
  EXPECT_EQ(sum_to(Tensor::ones({2, 3, 4}), {3, 1}).to_vector(), (std::vector<float>{8, 8, 8}));
}

TEST(Tensor, ShapeOpsForward) {
  Tensor a = Tensor::from_vector({2, 3}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(permute(a, {1, 0}).to_vector(), (std::vector<float>{1, 4, 2, 5, 3, 6}));
  EXPECT_EQ(transpose(a).to_vector(), permute(a, {1, 0}).to_vector());
  EXPECT_EQ(reshape(a, {3, -1}).shape(), (Shape{3, 2}));
  Tensor c = concat({a, Tensor::full({2, 1}, 9)}, 1);
  EXPECT_EQ(c.to_vector(), (std::vector<float>{1, 2, 3, 9, 4, 5, 6, 9}));
  EXPECT_EQ(narrow(c, 1, 1, 2).to_vector(), (std::vector<float>{2, 3, 5, 6}));
  EXPECT_EQ(narrow(c, 1, 1, 2).shape(), (Shape{2, 2}));
  EXPECT_EQ(narrow(c, 0, 1, 1).to_vector(), (std::vector<float>{4, 5, 6, 9}));
  EXPECT_THROW(narrow(c, 1, 3, 2), ShapeError);
  EXPECT_THROW(narrow(c, 1, -1, 1), ShapeError);
  EXPECT_EQ(zero_pad(a, 1, 1, 2).to_vector(),
            (std::vector<float>{0, 1, 2, 3, 0, 0, 0, 4, 5, 6, 0, 0}));
  EXPECT_EQ(zero_pad(a, 0, 0, 1).shape(), (Shape{3, 3}));
  EXPECT_THROW(zero_pad(a, 1, -1, 0), ShapeError);
  Tensor rows = index_select(a, 0, Tensor::from_vector({3}, {1, 1, 0}));
  EXPECT_EQ(rows.to_vector(), (std::vector<float>{4, 5, 6, 4, 5, 6, 1, 2, 3}));
  EXPECT_THROW(index_select(a, 0, Tensor::from_vector({1}, {2})), ShapeError);
  Tensor p = matmul(a, transpose(a));
  EXPECT_EQ(p.to_vector(), (std::vector<float>{14, 32, 32, 77}));
}

}  // namespace vqgrasp
