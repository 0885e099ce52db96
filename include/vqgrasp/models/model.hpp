// Model: a Module with a factory name, its options as JSON (stored in checkpoints) and a forward
// pass whose outputs are named. GraspModel: a model that maps an image [N, C, H, W] to the four
// grasp maps (quality, cos 2θ, sin 2θ, opening width), each [N, 1, H, W].
#pragma once

#include <array>
#include <memory>
#include <string>

#include "vqgrasp/grasp/network_maps.hpp"
#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::models {

class Model : public nn::Module {
 public:
  using Module::Module;
  /// The factory name: "ggcnn", "ggcnn2", "grconvnet3", "vqvae", "rggcnn" or "rggcnn2".
  virtual std::string name() const = 0;
  /// The options the model was built with, as a JSON object (make_model accepts it back).
  virtual std::string options_json() const = 0;
  virtual std::int64_t input_channels() const = 0;
  /// Every output of a forward pass, by name.
  virtual nn::NamedTensors forward_outputs(const Tensor& x) = 0;
  /// Whether an exported graph (ONNX) gives the output `name`: all do, but those only training
  /// uses (the VQ-VAE's loss).
  virtual bool exports_output(const std::string& /*name*/) const { return true; }
};

class GraspModel : public Model {
 public:
  using Model::Model;
  /// Quality, cos 2θ, sin 2θ and opening width: each [N, 1, H, W].
  virtual grasp::NetworkMaps<Tensor> forward(const Tensor& x) = 0;
  /// {"pos", "cos", "sin", "width"} (dougsm/ggcnn's names, as the heads' checkpoint keys).
  nn::NamedTensors forward_outputs(const Tensor& x) override;

 protected:
  /// Registers the four heads as children pos_output, cos_output, sin_output, width_output
  /// (dougsm/ggcnn's names): convs channels -> 1 with `kernel` and no padding.
  void register_heads(std::int64_t channels, std::int64_t kernel, nn::WeightInit init,
                      Generator& gen);
  grasp::NetworkMaps<Tensor> apply_heads(const Tensor& features);
  /// The same with each head's own features, in the order quality, cos, sin, width.
  grasp::NetworkMaps<Tensor> apply_heads(const std::array<Tensor, 4>& features);

 private:
  std::shared_ptr<nn::Conv2d> pos_, cos_, sin_, width_;
};

}  // namespace vqgrasp::models
