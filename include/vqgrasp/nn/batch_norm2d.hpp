// BatchNorm2d layer, as torch.nn.BatchNorm2d (affine, tracking running statistics): parameters
// weight and bias, buffers running_mean, running_var and num_batches_tracked, PyTorch's names, so
// its state dicts load. A training module normalises by the batch's statistics and updates the
// running ones; an evaluating or frozen one uses the running statistics (PyTorch keeps batch
// statistics for a frozen module in training mode; here a frozen module is a fixed function).
#pragma once

#include "vqgrasp/core/batch_norm.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

struct BatchNorm2dOptions {
  explicit BatchNorm2dOptions(std::int64_t channels) : channels(channels) {}
  std::int64_t channels;
  float momentum = 0.1f;
  float eps = 1e-5f;
};

class BatchNorm2d : public Layer {
 public:
  explicit BatchNorm2d(const BatchNorm2dOptions& options);
  /// x [N, channels, H, W] -> same shape.
  Tensor forward(const Tensor& x) override;
  const BatchNorm2dOptions& options() const { return options_; }

 private:
  void reset_own_parameters(Generator& gen) override;

  BatchNorm2dOptions options_;
  Tensor weight_, bias_, running_mean_, running_var_, batches_tracked_;
};

}  // namespace vqgrasp::nn
