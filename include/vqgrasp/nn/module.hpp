// Module: the base of every layer and model, like torch::nn::Module. It owns named parameters and
// buffers (in registration order) and named children, and gives them dotted names
// ("encoder.res.0.conv1.weight") that checkpoints use as keys. It also carries the training flag,
// freezing (no gradients for the parameters, no buffer updates) and re-initialisation.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {
class Generator;
}

namespace vqgrasp::nn {

using NamedTensors = std::vector<std::pair<std::string, Tensor>>;

class Module {
 public:
  explicit Module(std::string type_name) : type_name_(std::move(type_name)) {}
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  /// "Conv2d", "Sequential", "GGCNN2", ...
  const std::string& type_name() const { return type_name_; }
  /// Dotted path of this module inside the module it was last registered into ("" for a root).
  const std::string& path() const { return path_; }

  /// Parameters of this module and its descendants, depth first in registration order.
  NamedTensors named_parameters() const;
  std::vector<Tensor> parameters() const;
  NamedTensors named_buffers() const;
  /// Parameters then buffers: what a checkpoint stores.
  NamedTensors state() const;
  /// Direct children, in registration order.
  const std::vector<std::pair<std::string, std::shared_ptr<Module>>>& children() const {
    return children_;
  }
  /// The descendant at a dotted path ("" is this module); ValueError naming the path if absent.
  Module& submodule(const std::string& dotted_path);

  /// Number of parameter elements here and below.
  std::int64_t parameter_count() const;
  /// Number of parameter elements owned directly by this module (not its children).
  std::int64_t own_parameter_count() const;

  /// Training mode (the default) or evaluation mode, for this module and its descendants.
  void train(bool on = true);
  void eval() { train(false); }
  bool is_training() const { return training_; }

  /// Frozen: parameters here and below stop requiring gradients and buffers stop updating.
  void set_frozen(bool frozen);
  bool frozen() const { return frozen_; }
  /// Whether a forward pass may update buffers (training and not frozen).
  bool updates_buffers() const { return training_ && !frozen_; }

  /// Clears the gradients of every parameter here and below.
  void zero_grad();

  /// Draws fresh values for every parameter and resets every buffer here and below, with the
  /// same distributions as at construction; tensors are overwritten in place, so optimisers
  /// and other handles keep pointing at them.
  void reset_parameters(Generator& gen);

 protected:
  /// Registers a parameter (requires grad unless this module is frozen); returns its handle.
  Tensor register_parameter(const std::string& name, Tensor value);
  Tensor register_buffer(const std::string& name, Tensor value);
  template <typename M>
  std::shared_ptr<M> register_module(const std::string& name, std::shared_ptr<M> child) {
    add_child(name, child);
    return child;
  }
  /// Re-initialises this module's own parameters and buffers (not its children's).
  virtual void reset_own_parameters(Generator& /*gen*/) {}

 private:
  void add_child(const std::string& name, std::shared_ptr<Module> child);
  void set_path(const std::string& path);
  void collect(const std::string& prefix, bool buffers, NamedTensors& out) const;

  std::string type_name_;
  std::string path_;
  NamedTensors parameters_;
  NamedTensors buffers_;
  std::vector<std::pair<std::string, std::shared_ptr<Module>>> children_;
  bool training_ = true;
  bool frozen_ = false;
};

/// A module with one tensor in and one tensor out. Calling it runs forward() and reports the
/// output to an active ShapeTrace (see trace.hpp).
class Layer : public Module {
 public:
  using Module::Module;
  Tensor operator()(const Tensor& x);
  virtual Tensor forward(const Tensor& x) = 0;
};

}  // namespace vqgrasp::nn
