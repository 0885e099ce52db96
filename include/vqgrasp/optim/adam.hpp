// Adam (Kingma & Ba 2015) exactly as torch.optim.Adam (amsgrad off): L2 weight decay added to
// the gradient, bias-corrected moments, eps added after dividing sqrt(v) by sqrt(1 - beta2^t).
#pragma once

#include "vqgrasp/optim/optimizer.hpp"

namespace vqgrasp::optim {

struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;
};

class Adam : public Optimizer {
 public:
  /// State per parameter: exp_avg, exp_avg_sq, step.
  Adam(nn::NamedTensors parameters, const AdamOptions& options = {});
  void step() override;
  std::string name() const override { return "adam"; }
  std::string options_json() const override;
  double learning_rate() const override { return options_.lr; }
  void set_learning_rate(double lr) override { options_.lr = lr; }
  const AdamOptions& options() const { return options_; }

 private:
  AdamOptions options_;
};

}  // namespace vqgrasp::optim
