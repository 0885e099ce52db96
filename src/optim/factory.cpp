// The optimiser factory: name + JSON options -> Adam or SGD.
#include "vqgrasp/optim/factory.hpp"

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>

#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/optim/sgd.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::optim {
namespace {
using nlohmann::json;

// Reads j[key] into `value` when present; ValueError naming the optimiser and key otherwise.
template <typename T>
void read(const json& j, const char* key, T& value, const std::string& name) {
  if (!j.contains(key)) return;
  try {
    value = j.at(key).get<T>();
  } catch (const json::exception&) {
    throw ValueError(name + " option '" + key + "' has the wrong type: " + j.at(key).dump());
  }
}
}  // namespace

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, nn::NamedTensors parameters,
                                          const std::string& options_json) {
  json j;
  try {
    j = json::parse(options_json.empty() ? "{}" : options_json);
  } catch (const json::exception& e) {
    throw ValueError(name + " options are not valid JSON: " + e.what());
  }
  const std::vector<std::string> keys =
      name == "adam" ? std::vector<std::string>{"lr", "betas", "eps", "weight_decay"}
      : name == "sgd"
          ? std::vector<std::string>{"lr", "momentum", "dampening", "weight_decay", "nesterov"}
          : throw ValueError("unknown optimiser '" + name + "' (known: adam, sgd)");
  if (!j.is_object()) throw ValueError(name + " options must be a JSON object");
  for (const auto& item : j.items())
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end())
      throw ValueError(name + ": unknown option '" + item.key() + "'");
  if (name == "adam") {
    AdamOptions o;
    std::array<double, 2> betas = {o.beta1, o.beta2};
    read(j, "lr", o.lr, name);
    read(j, "betas", betas, name);
    read(j, "eps", o.eps, name);
    read(j, "weight_decay", o.weight_decay, name);
    o.beta1 = betas[0];
    o.beta2 = betas[1];
    return std::make_unique<Adam>(std::move(parameters), o);
  }
  SGDOptions o;
  read(j, "lr", o.lr, name);
  read(j, "momentum", o.momentum, name);
  read(j, "dampening", o.dampening, name);
  read(j, "weight_decay", o.weight_decay, name);
  read(j, "nesterov", o.nesterov, name);
  return std::make_unique<SGD>(std::move(parameters), o);
}

}  // namespace vqgrasp::optim
