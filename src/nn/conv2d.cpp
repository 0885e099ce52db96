// Conv2d layer over the core's conv2d op.
#include "vqgrasp/nn/conv2d.hpp"

#include "vqgrasp/core/conv.hpp"

namespace vqgrasp::nn {

Conv2d::Conv2d(const Conv2dOptions& o, Generator& gen)
    : ConvLayer("Conv2d", {o.out_channels, o.in_channels, o.kernel_size, o.kernel_size},
                o.out_channels, o.bias, o.init, gen),
      options_(o) {}

Tensor Conv2d::forward(const Tensor& x) {
  return conv2d(x, weight(), bias(),
                Conv2dParams{options_.stride, options_.padding, options_.dilation});
}

}  // namespace vqgrasp::nn
