// ConvTranspose2d layer over the core's conv_transpose2d op.
#include "vqgrasp/nn/conv_transpose2d.hpp"

#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

ConvTranspose2d::ConvTranspose2d(const ConvTranspose2dOptions& options, Generator& gen)
    : Layer("ConvTranspose2d"), options_(options) {
  if (options.in_channels <= 0 || options.out_channels <= 0 || options.kernel_size <= 0)
    throw ValueError("ConvTranspose2d: channels and kernel size must be positive");
  weight_ = register_parameter("weight", Tensor::zeros({options.in_channels, options.out_channels,
                                                        options.kernel_size, options.kernel_size}));
  if (options.bias) bias_ = register_parameter("bias", Tensor::zeros({options.out_channels}));
  // Workaround: the core's backward walk dereferences an undefined (null) op input, so a layer
  // without bias passes a constant zero bias instead of none (reported to the core's owner).
  if (!options.bias) no_bias_ = Tensor::zeros({options.out_channels});
  reset_own_parameters(gen);
}

void ConvTranspose2d::reset_own_parameters(Generator& gen) {
  init::init_weight(weight_, options_.init, gen);
  if (bias_.defined()) init::bias_uniform(bias_, weight_.shape(), gen);
}

Tensor ConvTranspose2d::forward(const Tensor& x) {
  return conv_transpose2d(
      x, weight_, bias_.defined() ? bias_ : no_bias_,
      vqgrasp::ConvTranspose2dOptions{options_.stride, options_.padding, options_.output_padding,
                                      options_.dilation});
}

}  // namespace vqgrasp::nn
