// SGD with momentum: torch.optim.SGD's update, element by element.
#include "vqgrasp/optim/sgd.hpp"

#include <nlohmann/json.hpp>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::optim {

SGD::SGD(nn::NamedTensors parameters, const SGDOptions& options)
    : Optimizer(std::move(parameters)), options_(options) {
  if (!(options.lr >= 0) || !(options.momentum >= 0) || !(options.weight_decay >= 0))
    throw ValueError("SGD: invalid options " + options_json());
  if (options.nesterov && (options.momentum <= 0 || options.dampening != 0))
    throw ValueError("SGD: Nesterov momentum requires a momentum and zero dampening");
  create_state({"momentum_buffer"});
}

void SGD::step() {
  const SGDOptions& o = options_;
  const float lr = static_cast<float>(o.lr), momentum = static_cast<float>(o.momentum);
  const float keep = static_cast<float>(1 - o.dampening);
  const float weight_decay = static_cast<float>(o.weight_decay);
  for (Slot& slot : slots()) {
    const Tensor grad = slot.parameter.grad();
    if (!grad.defined()) continue;
    const bool first = slot.step.item() == 0.0f;
    slot.step.data()[0] += 1.0f;
    float* p = slot.parameter.data();
    const float* g = grad.data();
    float* buf = slot.buffers[0].data();
    for (std::int64_t i = 0; i < slot.parameter.numel(); ++i) {
      float d = weight_decay != 0.0f ? g[i] + weight_decay * p[i] : g[i];
      if (momentum != 0.0f) {
        buf[i] = first ? d : buf[i] * momentum + keep * d;
        d = o.nesterov ? d + momentum * buf[i] : buf[i];
      }
      p[i] -= lr * d;
    }
  }
}

std::string SGD::options_json() const {
  return nlohmann::json{{"lr", options_.lr},
                        {"momentum", options_.momentum},
                        {"dampening", options_.dampening},
                        {"weight_decay", options_.weight_decay},
                        {"nesterov", options_.nesterov}}
      .dump();
}

}  // namespace vqgrasp::optim
