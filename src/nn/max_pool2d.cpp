// MaxPool2d layer over the core's max_pool2d op.
#include "vqgrasp/nn/max_pool2d.hpp"

namespace vqgrasp::nn {

MaxPool2d::MaxPool2d(const MaxPool2dOptions& options) : Layer("MaxPool2d"), options_(options) {}

Tensor MaxPool2d::forward(const Tensor& x) {
  return max_pool2d(x, options_);
}

}  // namespace vqgrasp::nn
