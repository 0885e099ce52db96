// ConvTranspose2d layer over the core's conv_transpose2d op.
#include "vqgrasp/nn/conv_transpose2d.hpp"

#include "vqgrasp/core/conv.hpp"

namespace vqgrasp::nn {

ConvTranspose2d::ConvTranspose2d(const ConvTranspose2dOptions& o, Generator& gen)
    : ConvLayer("ConvTranspose2d", {o.in_channels, o.out_channels, o.kernel_size, o.kernel_size},
                o.out_channels, o.bias, o.init, gen),
      options_(o) {}

Tensor ConvTranspose2d::forward(const Tensor& x) {
  return conv_transpose2d(x, weight(), bias(),
                          ConvTranspose2dParams{options_.stride, options_.padding,
                                                options_.output_padding, options_.dilation});
}

}  // namespace vqgrasp::nn
