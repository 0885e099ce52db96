// Grasp and VQ-VAE losses.
#include "vqgrasp/train/losses.hpp"

#include <algorithm>

#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/loss.hpp"
#include "vqgrasp/core/reduce.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {

std::string to_string(WidthLoss loss) {
  return loss == WidthLoss::kGraspPixels ? "grasp-pixels" : "every-pixel";
}

WidthLoss parse_width_loss(const std::string& text) {
  if (text == "every-pixel") return WidthLoss::kEveryPixel;
  if (text == "grasp-pixels") return WidthLoss::kGraspPixels;
  throw ValueError("width loss '" + text + "': expected every-pixel or grasp-pixels");
}

namespace {
// The mean squared width error over the pixels whose quality target is positive.
Tensor grasp_pixel_mse(const Tensor& prediction, const Tensor& target, const Tensor& quality) {
  Tensor mask = Tensor::zeros(quality.shape());
  const float* q = quality.data();
  float* m = mask.data();
  std::int64_t count = 0;
  for (std::int64_t i = 0; i < quality.numel(); ++i)
    if (q[i] > 0) m[i] = 1, ++count;
  return sum(mask * square(prediction - target)) /
         static_cast<float>(std::max<std::int64_t>(count, 1));
}
}  // namespace

GraspLoss grasp_loss(const grasp::NetworkMaps<Tensor>& prediction,
                     const grasp::NetworkMaps<Tensor>& target, WidthLoss width_loss) {
  GraspLoss loss;
  const Tensor quality = mse_loss(prediction.quality, target.quality);
  const Tensor cos2 = mse_loss(prediction.cos2, target.cos2);
  const Tensor sin2 = mse_loss(prediction.sin2, target.sin2);
  const Tensor width = width_loss == WidthLoss::kGraspPixels
                           ? grasp_pixel_mse(prediction.width, target.width, target.quality)
                           : mse_loss(prediction.width, target.width);
  loss.total = quality + cos2 + sin2 + width;
  loss.quality = quality.item();
  loss.cos2 = cos2.item();
  loss.sin2 = sin2.item();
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

float inverse_variance(const Tensor& images, const Communicator& ranks) {
  const float* x = images.data();
  double moments[3] = {static_cast<double>(images.numel()), 0.0, 0.0};  // count, sum, squares
  for (std::int64_t i = 0; i < images.numel(); ++i) {
    moments[1] += x[i];
    moments[2] += static_cast<double>(x[i]) * x[i];
  }
  ranks.sum(moments, 3);
  const double n = moments[0];
  if (n == 0) throw ValueError("inverse_variance: no values");
  const double mean = moments[1] / n;
  const double variance = std::max(moments[2] / n - mean * mean, 0.0);
  return static_cast<float>(1.0 / std::max(variance, 1e-6));
}

}  // namespace vqgrasp::train
