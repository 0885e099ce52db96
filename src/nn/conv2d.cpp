// Conv2d layer over the core's conv2d op.
#include "vqgrasp/nn/conv2d.hpp"

#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

Conv2d::Conv2d(const Conv2dOptions& options, Generator& gen) : Layer("Conv2d"), options_(options) {
  if (options.in_channels <= 0 || options.out_channels <= 0 || options.kernel_size <= 0)
    throw ValueError("Conv2d: channels and kernel size must be positive");
  weight_ = register_parameter("weight", Tensor::zeros({options.out_channels, options.in_channels,
                                                        options.kernel_size, options.kernel_size}));
  if (options.bias) bias_ = register_parameter("bias", Tensor::zeros({options.out_channels}));
  // Workaround: the core's backward walk dereferences an undefined (null) op input, so a layer
  // without bias passes a constant zero bias instead of none (reported to the core's owner).
  if (!options.bias) no_bias_ = Tensor::zeros({options.out_channels});
  reset_own_parameters(gen);
}

void Conv2d::reset_own_parameters(Generator& gen) {
  init::init_weight(weight_, options_.init, gen);
  if (bias_.defined()) init::bias_uniform(bias_, weight_.shape(), gen);
}

Tensor Conv2d::forward(const Tensor& x) {
  return conv2d(x, weight_, bias_.defined() ? bias_ : no_bias_,
                vqgrasp::Conv2dOptions{options_.stride, options_.padding, options_.dilation});
}

}  // namespace vqgrasp::nn
