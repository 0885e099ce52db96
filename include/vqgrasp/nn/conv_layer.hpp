// ConvLayer: what Conv2d and ConvTranspose2d share — a weight (OIHW or IOHW) and an optional
// bias [out], drawn with the layer's WeightInit and PyTorch's bias rule.
#pragma once

#include "vqgrasp/nn/init.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

class ConvLayer : public Layer {
 public:
  Tensor weight() const { return weight_; }
  Tensor bias() const { return bias_; }  ///< undefined without bias

 protected:
  /// Registers "weight" of `weight_shape` and, with `bias`, "bias" [out_channels]; draws them.
  ConvLayer(const std::string& type_name, const Shape& weight_shape, std::int64_t out_channels,
            bool bias, WeightInit init, Generator& gen);
  void reset_own_parameters(Generator& gen) override;

 private:
  WeightInit init_;
  Tensor weight_;
  Tensor bias_;
};

}  // namespace vqgrasp::nn
