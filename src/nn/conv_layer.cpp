// ConvLayer: parameter registration and initialisation shared by the convolution layers.
#include "vqgrasp/nn/conv_layer.hpp"

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

ConvLayer::ConvLayer(const std::string& type_name, const Shape& weight_shape,
                     std::int64_t out_channels, bool bias, WeightInit init, Generator& gen)
    : Layer(type_name), init_(init) {
  for (std::int64_t size : weight_shape)
    if (size <= 0)
      throw ValueError(type_name + ": channels and kernel size must be positive, not weight " +
                       shape_string(weight_shape));
  weight_ = register_parameter("weight", Tensor::zeros(weight_shape));
  if (bias) bias_ = register_parameter("bias", Tensor::zeros({out_channels}));
  reset_own_parameters(gen);
}

void ConvLayer::reset_own_parameters(Generator& gen) {
  init::init_weight(weight_, init_, gen);
  if (bias_.defined()) init::bias_uniform(bias_, weight_.shape(), gen);
}

}  // namespace vqgrasp::nn
