// Grasp and VQ-VAE losses.
#include "vqgrasp/train/losses.hpp"

#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/loss.hpp"

namespace vqgrasp::train {

GraspLoss grasp_loss(const grasp::NetworkMaps<Tensor>& prediction,
                     const grasp::NetworkMaps<Tensor>& target) {
  GraspLoss loss;
  const Tensor quality = mse_loss(prediction.quality, target.quality);
  const Tensor cos2 = mse_loss(prediction.cos2, target.cos2);
  const Tensor sin2 = mse_loss(prediction.sin2, target.sin2);
  const Tensor width = mse_loss(prediction.width, target.width);
  loss.total = quality + cos2 + sin2 + width;
  loss.quality = quality.item();
  loss.cos2 = cos2.item();
  loss.sin2 = sin2.item();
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
