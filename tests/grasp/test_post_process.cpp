// GGCNN's post-processing: scipy's Gaussian filter semantics and the map conversions.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/grasp/post_process.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {
namespace {

// The normalised weights of scipy's kernel: exp(-x^2 / 2 sigma^2) for |x| <= radius.
std::vector<double> weights(double sigma, int radius) {
  std::vector<double> w;
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += std::exp(-0.5 * i * i / (sigma * sigma));
  for (int i = -radius; i <= radius; ++i)
    w.push_back(std::exp(-0.5 * i * i / (sigma * sigma)) / sum);
  return w;
}

cv::Mat constant(cv::Size size, float value) {
  return cv::Mat(size, CV_32FC1, cv::Scalar(value));
}

}  // namespace

TEST(GaussianFilter, ImpulseGivesTheKernelTruncatedAtFourSigma) {
  cv::Mat image = constant({41, 41}, 0.0f);
  image.at<float>(20, 20) = 1.0f;
  const std::vector<double> w = weights(2.0, 8);  // radius int(4 * 2 + 0.5) = 8
  const cv::Mat out = gaussian_filter(image, 2.0);
  for (int dy = -10; dy <= 10; ++dy)
    for (int dx = -10; dx <= 10; ++dx) {
      const bool inside = std::abs(dx) <= 8 && std::abs(dy) <= 8;
      const double expected = inside ? w[dx + 8] * w[dy + 8] : 0.0;
      EXPECT_NEAR(out.at<float>(20 + dy, 20 + dx), expected, 1e-7) << dx << "," << dy;
    }
}

TEST(GaussianFilter, BordersRepeatTheEdgePixel) {
  cv::Mat image = constant({20, 20}, 0.0f);
  image.at<float>(0, 0) = 1.0f;
  // 'nearest': the corner pixel stands for every pixel beyond it, so the corner output is the
  // kernel's mass at offsets -4 ... 0 squared (sigma 1, radius 4).
  const std::vector<double> w = weights(1.0, 4);
  double mass = 0;
  for (int i = 0; i <= 4; ++i) mass += w[i];
  const cv::Mat out = gaussian_filter(image, 1.0);
  EXPECT_NEAR(out.at<float>(0, 0), mass * mass, 1e-7);
  const cv::Mat flat = gaussian_filter(constant({7, 9}, 3.5f), 2.0);
  EXPECT_NEAR(cv::norm(flat - constant({7, 9}, 3.5f), cv::NORM_INF), 0.0, 1e-6);
  EXPECT_EQ(flat.type(), CV_32FC1);
}

TEST(PostProcess, ConvertsAngleAndWidthOfConstantMaps) {
  const cv::Size size(30, 20);
  const double angle = -0.7;
  NetworkMaps<cv::Mat> raw{
      constant(size, 0.6f), constant(size, static_cast<float>(std::cos(2 * angle))),
      constant(size, static_cast<float>(std::sin(2 * angle))), constant(size, 0.4f)};
  const DetectionMaps maps = post_process(raw);
  EXPECT_NEAR(maps.quality.at<float>(10, 15), 0.6, 1e-6);
  EXPECT_NEAR(maps.angle.at<float>(3, 4), angle, 1e-6);
  EXPECT_NEAR(maps.width.at<float>(19, 29), 0.4 * 150, 1e-4);
}

TEST(PostProcess, SmoothsEachMapWithItsOwnSigma) {
  const cv::Size size(40, 40);
  NetworkMaps<cv::Mat> raw{constant(size, 0), constant(size, 1), constant(size, 0),
                           constant(size, 0)};
  raw.quality.at<float>(20, 20) = 1;
  raw.width.at<float>(20, 20) = 1;
  const DetectionMaps maps = post_process(raw);
  EXPECT_NEAR(maps.quality.at<float>(20, 20), std::pow(weights(2.0, 8)[8], 2), 1e-7);
  EXPECT_NEAR(maps.width.at<float>(20, 20), 150 * std::pow(weights(1.0, 4)[4], 2), 1e-4);
}

TEST(PostProcess, RejectsMapsOfDifferentSizes) {
  NetworkMaps<cv::Mat> raw{constant({10, 10}, 0), constant({10, 10}, 1), constant({10, 9}, 0),
                           constant({10, 10}, 0)};
  EXPECT_THROW(post_process(raw), ShapeError);
}

}  // namespace vqgrasp::grasp
