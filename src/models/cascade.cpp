// Cascade (RGGCNN, RGGCNN2): VQ-VAE representation -> decoder -> grasp network.
#include "vqgrasp/models/cascade.hpp"

#include <cmath>

#include "options_json.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/profiler.hpp"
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
  Tensor quantized, decoded;
  {
    const profiler::Part part("encoder and quantizer");
    quantized = vqvae_->encode(x).quantized;
  }
  {
    const profiler::Part part("decoder");
    decoded = vqvae_->decoder()(quantized);
  }
  const profiler::Part part("grasp network");
  return grasp_->forward(decoded);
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

namespace {
double standard_deviation(const Tensor& t) {
  const std::vector<float> v = t.to_vector();
  double sum = 0, squares = 0;
  for (float x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  for (float x : v) squares += (x - mean) * (x - mean);
  return std::sqrt(squares / static_cast<double>(v.size()));
}
}  // namespace

double Cascade::match_decoder_output_scale(const Tensor& input) {
  double decoded = 0;
  {
    autograd::NoGradGuard no_grad;
    decoded = standard_deviation(vqvae_->decoder()(vqvae_->encode(input).quantized));
  }
  const double wanted = standard_deviation(input);
  if (!(wanted > 0) || !(decoded > 0) || !std::isfinite(wanted / decoded))
    throw ValueError("cascade: cannot match the decoder's output scale: input spread " +
                     std::to_string(wanted) + ", decoder output spread " + std::to_string(decoded));
  const double gain = wanted / decoded;
  vqvae_->decoder().scale_output(static_cast<float>(gain));
  return gain;
}

}  // namespace vqgrasp::models
