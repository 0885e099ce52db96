// Grasp and VQ-VAE losses.
#include "vqgrasp/train/losses.hpp"

#include <algorithm>

#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/loss.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {

GraspLoss grasp_loss(const models::GraspMaps& prediction, const models::GraspMaps& target) {
  GraspLoss loss;
  const Tensor pos = mse_loss(prediction.pos, target.pos);
  const Tensor cos = mse_loss(prediction.cos, target.cos);
  const Tensor sin = mse_loss(prediction.sin, target.sin);
  const Tensor width = mse_loss(prediction.width, target.width);
  loss.total = pos + cos + sin + width;
  loss.pos = pos.item();
  loss.cos = cos.item();
  loss.sin = sin.item();
  loss.width = width.item();
  return loss;
}

VQVAELoss vqvae_loss(const models::VQVAEOutput& output, const Tensor& image,
                     float reconstruction_weight) {
  VQVAELoss loss;
  const Tensor reconstruction = mse_loss(output.reconstruction, image);
  loss.total = mul(reconstruction, reconstruction_weight) + output.vq.loss;
  loss.reconstruction = reconstruction.item();
  loss.quantizer = output.vq.loss.item();
  return loss;
}

float inverse_variance(const Tensor& images) {
  const std::int64_t n = images.numel();
  if (n == 0) throw ValueError("inverse_variance: no values");
  const float* x = images.data();
  double sum = 0.0, squares = 0.0;
  for (std::int64_t i = 0; i < n; ++i) {
    sum += x[i];
    squares += static_cast<double>(x[i]) * x[i];
  }
  const double mean = sum / static_cast<double>(n);
  const double variance = std::max(squares / static_cast<double>(n) - mean * mean, 0.0);
  return static_cast<float>(1.0 / std::max(variance, 1e-6));
}

}  // namespace vqgrasp::train
