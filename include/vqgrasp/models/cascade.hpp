// The cascades of the RGGCNN papers: a VQ-VAE's representation (encoder, pre-quantisation conv,
// quantizer; frozen in phase 2) feeds a freshly initialised VQ-VAE decoder whose C-channel
// output goes into a grasp network. RGGCNN uses GGCNN (Shukla et al., SPCOM 2020), RGGCNN2
// uses GGCNN2. Children: "vqvae" (a whole VQVAE, so a phase-1 checkpoint loads under the prefix
// "vqvae.") and "grasp" (the grasp network).
#pragma once

#include <memory>

#include "vqgrasp/models/vqvae.hpp"

namespace vqgrasp::models {

class Cascade : public GraspModel {
 public:
  /// Requires grasp->input_channels() == vqvae options' input_channels.
  Cascade(const VQVAEOptions& vqvae, std::shared_ptr<GraspModel> grasp, Generator& gen);
  grasp::NetworkMaps<Tensor> forward(const Tensor& x) override;

  /// "rggcnn" or "rggcnn2": "r" + the grasp network's name.
  std::string name() const override { return "r" + grasp_->name(); }
  /// {"vqvae": {...}, "<grasp network name>": {...}}.
  std::string options_json() const override;
  std::int64_t input_channels() const override { return vqvae_->input_channels(); }

  /// Phase 2: freezes the encoder, pre-quantisation conv and quantizer.
  void freeze_representation();
  /// Phase 2: draws fresh decoder weights.
  void reinitialise_decoder(Generator& gen);
  /// Phase 2, optional: scales the decoder's last layer so that its output on `input` has the
  /// standard deviation of `input` itself. A freshly drawn decoder gives the grasp network an
  /// input about 1/6 of an image's spread (docs/accuracy.md §9); GGCNN2 alone sees the image.
  /// Returns the gain applied. ValueError when `input` or the decoder's output is constant.
  double match_decoder_output_scale(const Tensor& input);

  VQVAE& vqvae() { return *vqvae_; }
  GraspModel& grasp() { return *grasp_; }

 private:
  std::shared_ptr<VQVAE> vqvae_;
  std::shared_ptr<GraspModel> grasp_;
};

}  // namespace vqgrasp::models
