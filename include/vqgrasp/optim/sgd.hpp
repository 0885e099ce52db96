// SGD with momentum exactly as torch.optim.SGD: L2 weight decay added to the gradient, the
// momentum buffer starts as the first gradient, dampening, optional Nesterov.
#pragma once

#include "vqgrasp/optim/optimizer.hpp"

namespace vqgrasp::optim {

struct SGDOptions {
  double lr = 1e-2;
  double momentum = 0.0;
  double dampening = 0.0;
  double weight_decay = 0.0;
  bool nesterov = false;  ///< requires momentum > 0 and dampening 0, as PyTorch
};

class SGD : public Optimizer {
 public:
  /// State per parameter: momentum_buffer, step.
  SGD(nn::NamedTensors parameters, const SGDOptions& options = {});
  void step() override;
  std::string name() const override { return "sgd"; }
  std::string options_json() const override;
  double learning_rate() const override { return options_.lr; }
  void set_learning_rate(double lr) override { options_.lr = lr; }
  const SGDOptions& options() const { return options_; }

 private:
  SGDOptions options_;
};

}  // namespace vqgrasp::optim
