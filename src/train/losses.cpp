// Grasp and VQ-VAE losses.
#include "vqgrasp/train/losses.hpp"

#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/loss.hpp"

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

VQVAELoss vqvae_loss(const models::VQVAEOutput& output, const Tensor& image) {
  VQVAELoss loss;
  const Tensor reconstruction = mse_loss(output.reconstruction, image);
  loss.total = reconstruction + output.vq.loss;
  loss.reconstruction = reconstruction.item();
  loss.quantizer = output.vq.loss.item();
  return loss;
}

}  // namespace vqgrasp::train
