// The grasp loss is the sum of the four maps' mean squared errors (the width's over every pixel or
// over the grasp pixels alone), with gradients to each map;
// the VQ-VAE loss weighs its reconstruction term by the inverse variance of the images.
#include <gtest/gtest.h>

#include "vqgrasp/core/gradcheck.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/losses.hpp"

namespace vqgrasp::train {

TEST(GraspLoss, SumOfFourMeanSquaredErrors) {
  const Shape s{2, 1, 3, 3};
  grasp::NetworkMaps<Tensor> prediction{Tensor::full(s, 1.0f), Tensor::full(s, 2.0f),
                                        Tensor::zeros(s), Tensor::full(s, 0.5f)};
  grasp::NetworkMaps<Tensor> target{Tensor::zeros(s), Tensor::zeros(s), Tensor::zeros(s),
                                    Tensor::zeros(s)};
  const GraspLoss loss = grasp_loss(prediction, target);
  EXPECT_FLOAT_EQ(loss.quality, 1.0f);
  EXPECT_FLOAT_EQ(loss.cos2, 4.0f);
  EXPECT_FLOAT_EQ(loss.sin2, 0.0f);
  EXPECT_FLOAT_EQ(loss.width, 0.25f);
  EXPECT_FLOAT_EQ(loss.total.item(), 5.25f);
}

TEST(GraspLoss, GradientsReachEveryMap) {
  Generator gen(3);
  const Shape s{1, 1, 4, 4};
  std::vector<Tensor> inputs;
  for (int i = 0; i < 4; ++i) inputs.push_back(Tensor::uniform(s, -1, 1, gen, true));
  const grasp::NetworkMaps<Tensor> target{
      Tensor::uniform(s, -1, 1, gen), Tensor::uniform(s, -1, 1, gen),
      Tensor::uniform(s, -1, 1, gen), Tensor::uniform(s, -1, 1, gen)};
  const GradcheckResult r = gradcheck(
      [&](const std::vector<Tensor>& in) {
        return grasp_loss({in[0], in[1], in[2], in[3]}, target).total;
      },
      inputs);
  EXPECT_TRUE(r.ok) << r.report;
  EXPECT_EQ(r.checked, 64);
}

// The width on the grasp pixels alone: 2 of the 8 pixels have a positive quality target, with
// width errors 0.5 and 0.25 -> (0.25 + 0.0625) / 2; the other pixels' errors do not count.
TEST(GraspLoss, GraspPixelWidthCountsOnlyWhereTheQualityTargetIsPositive) {
  const Shape s{2, 1, 2, 2};
  Tensor quality = Tensor::zeros(s), width = Tensor::zeros(s);
  quality.data()[1] = 1.0f, width.data()[1] = 0.5f;
  quality.data()[6] = 1.0f, width.data()[6] = 0.25f;
  const grasp::NetworkMaps<Tensor> target{quality, Tensor::zeros(s), Tensor::zeros(s), width};
  const grasp::NetworkMaps<Tensor> prediction{quality, Tensor::zeros(s), Tensor::zeros(s),
                                              Tensor::zeros(s)};
  EXPECT_FLOAT_EQ(grasp_loss(prediction, target, WidthLoss::kGraspPixels).width,
                  (0.25f + 0.0625f) / 2);
  EXPECT_FLOAT_EQ(grasp_loss(prediction, target).width, (0.25f + 0.0625f) / 8);
  // No grasp pixel in the batch: no width error.
  const grasp::NetworkMaps<Tensor> empty{Tensor::zeros(s), Tensor::zeros(s), Tensor::zeros(s),
                                         width};
  EXPECT_FLOAT_EQ(grasp_loss(prediction, empty, WidthLoss::kGraspPixels).width, 0.0f);
  EXPECT_EQ(parse_width_loss(to_string(WidthLoss::kGraspPixels)), WidthLoss::kGraspPixels);
  EXPECT_EQ(parse_width_loss("every-pixel"), WidthLoss::kEveryPixel);
  EXPECT_THROW(parse_width_loss("grasp"), ValueError);
}

TEST(GraspLoss, GraspPixelWidthGradientsAgreeWithCentralDifferences) {
  Generator gen(5);
  const Shape s{1, 1, 4, 4};
  Tensor quality = Tensor::zeros(s);
  for (const int i : {1, 5, 6, 10}) quality.data()[i] = 1.0f;
  const grasp::NetworkMaps<Tensor> target{quality, Tensor::uniform(s, -1, 1, gen),
                                          Tensor::uniform(s, -1, 1, gen),
                                          Tensor::uniform(s, 0, 1, gen)};
  const GradcheckResult r = gradcheck(
      [&](const std::vector<Tensor>& in) {
        return grasp_loss({in[0], in[1], in[2], in[3]}, target, WidthLoss::kGraspPixels).total;
      },
      {Tensor::uniform(s, -1, 1, gen, true), Tensor::uniform(s, -1, 1, gen, true),
       Tensor::uniform(s, -1, 1, gen, true), Tensor::uniform(s, 0, 1, gen, true)});
  EXPECT_TRUE(r.ok) << r.report;
  EXPECT_EQ(r.checked, 64);
}

TEST(VQVAELoss, WeighsTheReconstructionAndReportsItUnweighted) {
  const Shape s{1, 1, 2, 2};
  models::VQVAEOutput output;
  output.reconstruction = Tensor::full(s, 1.0f);
  output.vq.loss = Tensor::full({}, 0.5f);
  const VQVAELoss loss = vqvae_loss(output, Tensor::zeros(s), 4.0f);
  EXPECT_FLOAT_EQ(loss.reconstruction, 1.0f);
  EXPECT_FLOAT_EQ(loss.quantizer, 0.5f);
  EXPECT_FLOAT_EQ(loss.total.item(), 4.5f);
}

TEST(VQVAELoss, InverseVarianceOfTheImages) {
  // Values 0, 1, 2, 3: mean 1.5, variance 1.25.
  EXPECT_FLOAT_EQ(inverse_variance(Tensor::from_vector({1, 1, 2, 2}, {0, 1, 2, 3})), 0.8f);
  EXPECT_FLOAT_EQ(inverse_variance(Tensor::full({4}, 7.0f)), 1e6f);  // a flat batch: capped
  EXPECT_THROW(inverse_variance(Tensor::zeros({0})), ValueError);
}

}  // namespace vqgrasp::train
