// The training objectives: the grasp loss of GGCNN/GGCNN2 (the sum of the mean squared errors of
// the four maps, as dougsm/ggcnn's compute_loss, or with the width's error on the grasp pixels) and
// the VQ-VAE's (reconstruction MSE plus the quantizer's codebook and commitment terms).
#pragma once

#include <string>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/models/vqvae.hpp"
#include "vqgrasp/support/communicator.hpp"

namespace vqgrasp::train {

struct GraspLoss {
  Tensor total;  ///< 0-d, differentiable
  float quality = 0, cos2 = 0, sin2 = 0, width = 0;
};

/// Where the width map's error counts.
enum class WidthLoss {
  kEveryPixel,   ///< GGCNN's: the mean squared error over every pixel (width 0 off the grasps)
  kGraspPixels,  ///< the mean squared error over the pixels whose quality target is positive
                 ///< (0 for a batch without any): the only widths post-processing reads
};
std::string to_string(WidthLoss loss);                ///< "every-pixel", "grasp-pixels"
WidthLoss parse_width_loss(const std::string& text);  ///< ValueError naming the text and choices

/// mse(quality) + mse(cos2) + mse(sin2) + the width term `width_loss` names; each target
/// [N, 1, H, W] like its prediction.
GraspLoss grasp_loss(const grasp::NetworkMaps<Tensor>& prediction,
                     const grasp::NetworkMaps<Tensor>& target,
                     WidthLoss width_loss = WidthLoss::kEveryPixel);

struct VQVAELoss {
  Tensor total;                             ///< 0-d, differentiable
  float reconstruction = 0, quantizer = 0;  ///< unweighted mse, the quantizer's loss
};

/// reconstruction_weight * mse(reconstruction, image) + the quantizer's loss; `reconstruction`
/// reports the unweighted mse.
VQVAELoss vqvae_loss(const models::VQVAEOutput& output, const Tensor& image,
                     float reconstruction_weight = 1.0f);

/// 1 / the variance of the values of `images` (at most 1e6): the reconstruction weight that makes
/// the VQ-VAE's reconstruction term the share of the images' variance it misses (van den Oord et
/// al.'s normalised MSE), so it is not dwarfed by the quantizer's terms. With `ranks`, `images` is
/// this rank's shard of a batch spread over them, and the variance is the whole batch's.
float inverse_variance(const Tensor& images, const Communicator& ranks = Communicator::self());

}  // namespace vqgrasp::train
