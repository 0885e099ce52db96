// Optimizer: the base of Adam and SGD. It holds named parameters (a module's
// named_parameters()), skips those without a gradient at a step (as PyTorch skips grad None),
// and exposes its state as named tensors "<parameter>.<slot>" so a checkpoint can store it.
#pragma once

#include <string>

#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::optim {

class Optimizer {
 public:
  explicit Optimizer(nn::NamedTensors parameters);
  virtual ~Optimizer() = default;
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  /// One update of every parameter that has a gradient.
  virtual void step() = 0;
  /// Clears the parameters' gradients.
  void zero_grad();
  /// The parameters it updates, in the order it was given them.
  const nn::NamedTensors& parameters() const { return parameters_; }

  /// "adam" or "sgd".
  virtual std::string name() const = 0;
  /// The hyper-parameters as a JSON object (stored beside the state in checkpoints).
  virtual std::string options_json() const = 0;
  virtual double learning_rate() const = 0;
  virtual void set_learning_rate(double lr) = 0;

  /// Handles to the state tensors (not copies): "conv1.weight.exp_avg", "conv1.weight.step", ...
  const nn::NamedTensors& state() const { return state_; }
  /// Copies saved state in; names and shapes must match exactly (ValueError listing every
  /// mismatch, starting with `source`).
  void load_state(const nn::NamedTensors& saved, const std::string& source);

 protected:
  struct Slot {
    Tensor parameter;
    std::vector<Tensor> buffers;  ///< per-optimiser state, in the order of buffer_names
    Tensor step;                  ///< 0-d: how many updates this parameter received
  };
  /// Creates zeroed state: one buffer per name (parameter-shaped) plus a step count.
  void create_state(const std::vector<std::string>& buffer_names);
  std::vector<Slot>& slots() { return slots_; }

 private:
  nn::NamedTensors parameters_;
  std::vector<Slot> slots_;
  nn::NamedTensors state_;
};

}  // namespace vqgrasp::optim
