// BatchNorm2d layer over the core's batch_norm2d op.
#include "vqgrasp/nn/batch_norm2d.hpp"

#include <algorithm>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

BatchNorm2d::BatchNorm2d(const BatchNorm2dOptions& o) : Layer("BatchNorm2d"), options_(o) {
  if (o.channels < 1) throw ValueError("BatchNorm2d: need at least one channel");
  const std::int64_t c = o.channels;
  weight_ = register_parameter("weight", Tensor::ones({c}));
  bias_ = register_parameter("bias", Tensor::zeros({c}));
  running_mean_ = register_buffer("running_mean", Tensor::zeros({c}));
  running_var_ = register_buffer("running_var", Tensor::ones({c}));
  batches_tracked_ = register_buffer("num_batches_tracked", Tensor::scalar(0.0f));
}

Tensor BatchNorm2d::forward(const Tensor& x) {
  BatchNormOptions o;
  o.batch_statistics = updates_buffers();
  o.update_running = o.batch_statistics;
  o.momentum = options_.momentum;
  o.eps = options_.eps;
  Tensor y = batch_norm2d(x, weight_, bias_, running_mean_, running_var_, o);
  if (o.update_running) batches_tracked_.data()[0] += 1.0f;
  return y;
}

void BatchNorm2d::reset_own_parameters(Generator& /*gen*/) {
  std::fill_n(weight_.data(), weight_.numel(), 1.0f);
  std::fill_n(bias_.data(), bias_.numel(), 0.0f);
  std::fill_n(running_mean_.data(), running_mean_.numel(), 0.0f);
  std::fill_n(running_var_.data(), running_var_.numel(), 1.0f);
  batches_tracked_.data()[0] = 0.0f;
}

}  // namespace vqgrasp::nn
