// The optimiser factory: name + JSON options -> Adam or SGD.
#include "vqgrasp/optim/factory.hpp"

#include <array>

#include "../nn/json_options.hpp"
#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/optim/sgd.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::optim {
using detail::read_option;

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, nn::NamedTensors parameters,
                                          const std::string& options_json) {
  const nlohmann::json j = detail::parse_options(options_json, name + " options");
  const std::vector<std::string> keys =
      name == "adam" ? std::vector<std::string>{"lr", "betas", "eps", "weight_decay"}
      : name == "sgd"
          ? std::vector<std::string>{"lr", "momentum", "dampening", "weight_decay", "nesterov"}
          : throw ValueError("unknown optimiser '" + name + "' (known: adam, sgd)");
  detail::check_keys(j, keys, name + " options");
  if (name == "adam") {
    AdamOptions o;
    std::array<double, 2> betas = {o.beta1, o.beta2};
    read_option(j, "lr", o.lr, name);
    read_option(j, "betas", betas, name);
    read_option(j, "eps", o.eps, name);
    read_option(j, "weight_decay", o.weight_decay, name);
    o.beta1 = betas[0];
    o.beta2 = betas[1];
    return std::make_unique<Adam>(std::move(parameters), o);
  }
  SGDOptions o;
  read_option(j, "lr", o.lr, name);
  read_option(j, "momentum", o.momentum, name);
  read_option(j, "dampening", o.dampening, name);
  read_option(j, "weight_decay", o.weight_decay, name);
  read_option(j, "nesterov", o.nesterov, name);
  return std::make_unique<SGD>(std::move(parameters), o);
}

}  // namespace vqgrasp::optim
