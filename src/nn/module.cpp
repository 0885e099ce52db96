// Module: registration, dotted names, modes, freezing and re-initialisation.
#include "vqgrasp/nn/module.hpp"

#include "vqgrasp/nn/trace.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {
namespace {
std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

void check_new_name(const Module& m, const std::string& name, const NamedTensors& params,
                    const NamedTensors& buffers,
                    const std::vector<std::pair<std::string, std::shared_ptr<Module>>>& children) {
  const auto taken = [&](const auto& list) {
    for (const auto& entry : list)
      if (entry.first == name) return true;
    return false;
  };
  if (name.empty() || name.find('.') != std::string::npos)
    throw ValueError(m.type_name() + ": invalid member name '" + name + "' (empty or dotted)");
  if (taken(params) || taken(buffers) || taken(children))
    throw ValueError(m.type_name() + ": name '" + name + "' is registered twice");
}
}  // namespace

Tensor Module::register_parameter(const std::string& name, Tensor value) {
  check_new_name(*this, name, parameters_, buffers_, children_);
  value.set_requires_grad(!frozen_);
  parameters_.emplace_back(name, value);
  return value;
}

Tensor Module::register_buffer(const std::string& name, Tensor value) {
  check_new_name(*this, name, parameters_, buffers_, children_);
  buffers_.emplace_back(name, value);
  return value;
}

void Module::add_child(const std::string& name, std::shared_ptr<Module> child) {
  check_new_name(*this, name, parameters_, buffers_, children_);
  if (!child) throw ValueError(type_name_ + ": child '" + name + "' is null");
  child->set_path(join(path_, name));
  children_.emplace_back(name, std::move(child));
}

void Module::set_path(const std::string& path) {
  path_ = path;
  for (auto& [name, child] : children_) child->set_path(join(path_, name));
}

void Module::collect(const std::string& prefix, bool buffers, NamedTensors& out) const {
  for (const auto& [name, t] : buffers ? buffers_ : parameters_)
    out.emplace_back(join(prefix, name), t);
  for (const auto& [name, child] : children_) child->collect(join(prefix, name), buffers, out);
}

NamedTensors Module::named_parameters() const {
  NamedTensors out;
  collect("", false, out);
  return out;
}

std::vector<Tensor> Module::parameters() const {
  std::vector<Tensor> out;
  for (auto& entry : named_parameters()) out.push_back(entry.second);
  return out;
}

NamedTensors Module::named_buffers() const {
  NamedTensors out;
  collect("", true, out);
  return out;
}

NamedTensors Module::state() const {
  NamedTensors out = named_parameters();
  collect("", true, out);
  return out;
}

Module& Module::submodule(const std::string& dotted_path) {
  Module* m = this;
  std::size_t start = 0;
  while (start < dotted_path.size()) {
    std::size_t end = dotted_path.find('.', start);
    if (end == std::string::npos) end = dotted_path.size();
    const std::string part = dotted_path.substr(start, end - start);
    Module* next = nullptr;
    for (auto& [name, child] : m->children_)
      if (name == part) next = child.get();
    if (!next)
      throw ValueError(type_name_ + " has no sub-module '" + dotted_path + "' (no '" + part +
                       "' in " + m->type_name_ + ")");
    m = next;
    start = end + 1;
  }
  return *m;
}

std::int64_t Module::own_parameter_count() const {
  std::int64_t n = 0;
  for (const auto& entry : parameters_) n += entry.second.numel();
  return n;
}

std::int64_t Module::parameter_count() const {
  std::int64_t n = own_parameter_count();
  for (const auto& entry : children_) n += entry.second->parameter_count();
  return n;
}

void Module::train(bool on) {
  training_ = on;
  for (auto& entry : children_) entry.second->train(on);
}

void Module::set_frozen(bool frozen) {
  frozen_ = frozen;
  for (auto& entry : parameters_) {
    entry.second.set_requires_grad(!frozen);
    if (frozen) entry.second.zero_grad();
  }
  for (auto& entry : children_) entry.second->set_frozen(frozen);
}

void Module::zero_grad() {
  for (auto& entry : named_parameters()) entry.second.zero_grad();
}

void Module::reset_parameters(Generator& gen) {
  reset_own_parameters(gen);
  for (auto& entry : children_) entry.second->reset_parameters(gen);
}

Tensor Layer::operator()(const Tensor& x) {
  Tensor y = forward(x);
  trace_output(*this, y);
  return y;
}

}  // namespace vqgrasp::nn
