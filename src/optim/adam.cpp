// Adam: torch.optim.Adam's single-tensor update, element by element.
#include "vqgrasp/optim/adam.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::optim {

Adam::Adam(nn::NamedTensors parameters, const AdamOptions& options)
    : Optimizer(std::move(parameters)), options_(options) {
  if (!(options.lr >= 0) || !(options.eps >= 0) || !(options.beta1 >= 0 && options.beta1 < 1) ||
      !(options.beta2 >= 0 && options.beta2 < 1) || !(options.weight_decay >= 0))
    throw ValueError("Adam: invalid options " + options_json());
  create_state({"exp_avg", "exp_avg_sq"});
}

void Adam::step() {
  const AdamOptions& o = options_;
  const float beta1 = static_cast<float>(o.beta1), beta2 = static_cast<float>(o.beta2);
  const float one_minus_beta1 = static_cast<float>(1 - o.beta1);
  const float one_minus_beta2 = static_cast<float>(1 - o.beta2);
  const float weight_decay = static_cast<float>(o.weight_decay);
  const float eps = static_cast<float>(o.eps);
  for (Slot& slot : slots()) {
    const Tensor grad = slot.parameter.grad();
    if (!grad.defined()) continue;
    const double t = slot.step.item() + 1.0;
    slot.step.data()[0] = static_cast<float>(t);
    const double bias_correction1 = 1 - std::pow(o.beta1, t);
    const float step_size = static_cast<float>(o.lr / bias_correction1);
    const float bias_correction2_sqrt = static_cast<float>(std::sqrt(1 - std::pow(o.beta2, t)));
    float* p = slot.parameter.data();
    const float* g = grad.data();
    float* m = slot.buffers[0].data();
    float* v = slot.buffers[1].data();
    for (std::int64_t i = 0; i < slot.parameter.numel(); ++i) {
      const float gi = weight_decay != 0.0f ? g[i] + weight_decay * p[i] : g[i];
      m[i] = m[i] * beta1 + one_minus_beta1 * gi;
      v[i] = v[i] * beta2 + one_minus_beta2 * gi * gi;
      const float denom = std::sqrt(v[i]) / bias_correction2_sqrt + eps;
      p[i] -= step_size * (m[i] / denom);
    }
  }
}

std::string Adam::options_json() const {
  return nlohmann::json{{"lr", options_.lr},
                        {"betas", {options_.beta1, options_.beta2}},
                        {"eps", options_.eps},
                        {"weight_decay", options_.weight_decay}}
      .dump();
}

}  // namespace vqgrasp::optim
