// Cascade (RGGCNN, RGGCNN2): VQ-VAE representation -> decoder -> grasp network.
#include "vqgrasp/models/cascade.hpp"

#include "options_json.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {

Cascade::Cascade(const VQVAEOptions& vqvae, std::shared_ptr<GraspModel> grasp, Generator& gen)
    : GraspModel("Cascade") {
  if (!grasp) throw ValueError("cascade: no grasp network");
  if (grasp->input_channels() != vqvae.input_channels)
    throw ValueError("cascade: the grasp network takes " + std::to_string(grasp->input_channels()) +
                     " channels but the VQ-VAE decoder gives " +
                     std::to_string(vqvae.input_channels));
  vqvae_ = register_module("vqvae", std::make_shared<VQVAE>(vqvae, gen));
  grasp_ = register_module("grasp", std::move(grasp));
}

grasp::NetworkMaps<Tensor> Cascade::forward(const Tensor& x) {
  return grasp_->forward(vqvae_->decoder()(vqvae_->encode(x).quantized));
}

std::string Cascade::options_json() const {
  return nlohmann::json{{"vqvae", nlohmann::json::parse(vqvae_->options_json())},
                        {grasp_->name(), nlohmann::json::parse(grasp_->options_json())}}
      .dump();
}

void Cascade::freeze_representation() {
  vqvae_->encoder().set_frozen(true);
  vqvae_->pre_quantization().set_frozen(true);
  vqvae_->quantizer().set_frozen(true);
}

void Cascade::reinitialise_decoder(Generator& gen) {
  vqvae_->decoder().reset_parameters(gen);
}

}  // namespace vqgrasp::models
