// Optimizer: parameters, zero_grad and named state.
#include "vqgrasp/optim/optimizer.hpp"

#include "vqgrasp/nn/state_dict.hpp"

namespace vqgrasp::optim {

Optimizer::Optimizer(nn::NamedTensors parameters) : parameters_(std::move(parameters)) {}

void Optimizer::zero_grad() {
  for (auto& entry : parameters_) entry.second.zero_grad();
}

void Optimizer::create_state(const std::vector<std::string>& buffer_names) {
  for (const auto& [name, p] : parameters_) {
    Slot slot{p, {}, Tensor::scalar(0.0f)};
    for (const std::string& buffer : buffer_names) {
      slot.buffers.push_back(Tensor::zeros(p.shape()));
      state_.emplace_back(name + "." + buffer, slot.buffers.back());
    }
    state_.emplace_back(name + ".step", slot.step);
    slots_.push_back(std::move(slot));
  }
}

void Optimizer::load_state(const nn::NamedTensors& saved, const std::string& source) {
  nn::load_named(state_, saved, source, name() + " optimiser state");
}

}  // namespace vqgrasp::optim
