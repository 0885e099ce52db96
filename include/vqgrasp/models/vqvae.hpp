// VQ-VAE (van den Oord et al. 2017) as the RGGCNN2 paper uses it: encoder (two 4x4 stride-2
// convs, a 3x3 conv, a residual stack), a 1x1 pre-quantisation conv to the code dimension, a
// VectorQuantizer, and a decoder (3x3 conv, residual stack, two 4x4 stride-2 transposed convs).
// A 300x300 image gives a 75x75 latent and a 300x300 reconstruction.
#pragma once

#include <memory>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"
#include "vqgrasp/nn/residual_block.hpp"
#include "vqgrasp/nn/vector_quantizer.hpp"

namespace vqgrasp::models {

/// The quantizer of vqgrasp's VQ-VAE: the layer's defaults, with idle codes restarted after 10
/// training batches (without it the codebook of a VQ-VAE trained on Cornell images collapses
/// to 2-4 codes in the first epoch; see docs/accuracy.md).
inline nn::VectorQuantizerOptions vqvae_quantizer_defaults() {
  nn::VectorQuantizerOptions q;
  q.restart_after = 10;
  return q;
}

struct VQVAEOptions {
  std::int64_t input_channels = 3;
  std::int64_t hidden_channels = 128;  ///< the encoder's first conv has half of these
  std::int64_t residual_hidden_channels = 32;
  std::int64_t residual_blocks = 2;
  nn::VectorQuantizerOptions quantizer = vqvae_quantizer_defaults();  ///< K 512, D 64, beta 0.25
};

/// conv1 4x4 s2 p1 C -> h/2, ReLU, conv2 4x4 s2 p1 h/2 -> h, ReLU, conv3 3x3 p1 h -> h, res.
class VQVAEEncoder : public nn::Layer {
 public:
  VQVAEEncoder(const VQVAEOptions& options, Generator& gen);
  /// [N, C, H, W] -> [N, h, H/4, W/4].
  Tensor forward(const Tensor& x) override;

 private:
  std::shared_ptr<nn::Conv2d> conv1_, conv2_, conv3_;
  std::shared_ptr<nn::ResidualStack> res_;
};

/// conv1 3x3 p1 D -> h, res, convt1 4x4 s2 p1 h -> h/2, ReLU, convt2 4x4 s2 p1 h/2 -> C.
class VQVAEDecoder : public nn::Layer {
 public:
  VQVAEDecoder(const VQVAEOptions& options, Generator& gen);
  /// [N, D, H, W] -> [N, C, 4H, 4W].
  Tensor forward(const Tensor& z) override;
  /// Multiplies the last layer's weight and bias by `gain`, so every output scales by it.
  void scale_output(float gain);

 private:
  std::shared_ptr<nn::Conv2d> conv1_;
  std::shared_ptr<nn::ResidualStack> res_;
  std::shared_ptr<nn::ConvTranspose2d> convt1_, convt2_;
};

struct VQVAEOutput {
  Tensor reconstruction;         ///< [N, C, H, W]
  nn::VectorQuantizerOutput vq;  ///< quantized latent, VQ loss, indices, usage
};

/// Children: encoder, pre_quantization, vq, decoder.
class VQVAE : public Model {
 public:
  VQVAE(const VQVAEOptions& options, Generator& gen);
  VQVAEOutput forward(const Tensor& x);
  /// Encoder, pre-quantisation conv and quantizer: the representation RGGCNN2 freezes.
  nn::VectorQuantizerOutput encode(const Tensor& x);
  /// {"reconstruction", "vq_loss", "indices"}.
  nn::NamedTensors forward_outputs(const Tensor& x) override;
  /// The reconstruction and the indices; the VQ loss only trains.
  bool exports_output(const std::string& name) const override { return name != "vq_loss"; }

  std::string name() const override { return "vqvae"; }
  std::string options_json() const override;
  std::int64_t input_channels() const override { return options_.input_channels; }
  const VQVAEOptions& options() const { return options_; }

  VQVAEEncoder& encoder() { return *encoder_; }
  nn::Conv2d& pre_quantization() { return *pre_quantization_; }
  nn::VectorQuantizer& quantizer() { return *vq_; }
  VQVAEDecoder& decoder() { return *decoder_; }

 private:
  VQVAEOptions options_;
  std::shared_ptr<VQVAEEncoder> encoder_;
  std::shared_ptr<nn::Conv2d> pre_quantization_;
  std::shared_ptr<nn::VectorQuantizer> vq_;
  std::shared_ptr<VQVAEDecoder> decoder_;
};

}  // namespace vqgrasp::models
