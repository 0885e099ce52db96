// VQ-VAE: encoder, pre-quantisation conv, quantizer and decoder.
#include "vqgrasp/models/vqvae.hpp"

#include "options_json.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
nn::ResidualStackOptions residual_options(const VQVAEOptions& o) {
  return {nn::ResidualBlockOptions{o.hidden_channels, o.residual_hidden_channels},
          o.residual_blocks};
}
}  // namespace

VQVAEEncoder::VQVAEEncoder(const VQVAEOptions& o, Generator& gen) : Layer("VQVAEEncoder") {
  const std::int64_t h = o.hidden_channels;
  using nn::Conv2d, nn::Conv2dOptions;
  conv1_ = register_module(
      "conv1", std::make_shared<Conv2d>(
                   Conv2dOptions(o.input_channels, h / 2, 4).with_stride(2).with_padding(1), gen));
  conv2_ = register_module(
      "conv2",
      std::make_shared<Conv2d>(Conv2dOptions(h / 2, h, 4).with_stride(2).with_padding(1), gen));
  conv3_ = register_module("conv3",
                           std::make_shared<Conv2d>(Conv2dOptions(h, h, 3).with_padding(1), gen));
  res_ = register_module("res", std::make_shared<nn::ResidualStack>(residual_options(o), gen));
}

Tensor VQVAEEncoder::forward(const Tensor& x) {
  return (*res_)((*conv3_)(relu((*conv2_)(relu((*conv1_)(x))))));
}

VQVAEDecoder::VQVAEDecoder(const VQVAEOptions& o, Generator& gen) : Layer("VQVAEDecoder") {
  const std::int64_t h = o.hidden_channels;
  using nn::ConvTranspose2d, nn::ConvTranspose2dOptions;
  conv1_ = register_module("conv1",
                           std::make_shared<nn::Conv2d>(
                               nn::Conv2dOptions(o.quantizer.code_dim, h, 3).with_padding(1), gen));
  res_ = register_module("res", std::make_shared<nn::ResidualStack>(residual_options(o), gen));
  convt1_ = register_module(
      "convt1", std::make_shared<ConvTranspose2d>(
                    ConvTranspose2dOptions(h, h / 2, 4).with_stride(2).with_padding(1), gen));
  convt2_ = register_module(
      "convt2",
      std::make_shared<ConvTranspose2d>(
          ConvTranspose2dOptions(h / 2, o.input_channels, 4).with_stride(2).with_padding(1), gen));
}

Tensor VQVAEDecoder::forward(const Tensor& z) {
  return (*convt2_)(relu((*convt1_)((*res_)((*conv1_)(z)))));
}

void VQVAEDecoder::scale_output(float gain) {
  for (Tensor t : {convt2_->weight(), convt2_->bias()}) {
    if (!t.defined()) continue;
    float* p = t.data();
    for (std::int64_t i = 0; i < t.numel(); ++i) p[i] *= gain;
  }
}

VQVAE::VQVAE(const VQVAEOptions& o, Generator& gen) : Model("VQVAE"), options_(o) {
  if (o.hidden_channels < 2 || o.hidden_channels % 2 != 0)
    throw ValueError("vqvae: hidden_channels must be even and >= 2, not " +
                     std::to_string(o.hidden_channels));
  encoder_ = register_module("encoder", std::make_shared<VQVAEEncoder>(o, gen));
  pre_quantization_ = register_module(
      "pre_quantization", std::make_shared<nn::Conv2d>(
                              nn::Conv2dOptions(o.hidden_channels, o.quantizer.code_dim, 1), gen));
  vq_ = register_module("vq", std::make_shared<nn::VectorQuantizer>(o.quantizer, gen));
  decoder_ = register_module("decoder", std::make_shared<VQVAEDecoder>(o, gen));
}

nn::VectorQuantizerOutput VQVAE::encode(const Tensor& x) {
  return vq_->forward((*pre_quantization_)((*encoder_)(x)));
}

VQVAEOutput VQVAE::forward(const Tensor& x) {
  VQVAEOutput out;
  out.vq = encode(x);
  out.reconstruction = (*decoder_)(out.vq.quantized);
  return out;
}

nn::NamedTensors VQVAE::forward_outputs(const Tensor& x) {
  VQVAEOutput out = forward(x);
  return {{"reconstruction", out.reconstruction},
          {"vq_loss", out.vq.loss},
          {"indices", out.vq.indices}};
}

std::string VQVAE::options_json() const {
  return to_json(options_).dump();
}

}  // namespace vqgrasp::models
