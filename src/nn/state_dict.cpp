// load_state: name and shape checks, then an in-place copy.
#include "vqgrasp/nn/state_dict.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

void load_named(const NamedTensors& destinations, const NamedTensors& tensors,
                const std::string& source, const std::string& owner) {
  std::map<std::string, Tensor> given;
  for (const auto& [name, t] : tensors) given.emplace(name, t);
  std::vector<std::string> problems;
  std::vector<std::pair<Tensor, Tensor>> copies;  // destination, source
  for (const auto& [name, target] : destinations) {
    const auto found = given.find(name);
    if (found == given.end()) {
      problems.push_back("missing '" + name + "' " + shape_string(target.shape()));
      continue;
    }
    if (found->second.shape() != target.shape())
      problems.push_back("'" + name + "' has shape " + shape_string(found->second.shape()) +
                         ", the " + owner + " expects " + shape_string(target.shape()));
    else
      copies.emplace_back(target, found->second);
    given.erase(found);
  }
  for (const auto& [name, t] : given)
    problems.push_back("unexpected '" + name + "' " + shape_string(t.shape()));
  if (!problems.empty()) {
    std::ostringstream message;
    message << source << ": does not fit the " << owner << " (" << problems.size() << " mismatch"
            << (problems.size() > 1 ? "es" : "") << "):";
    for (const std::string& p : problems) message << "\n  " << p;
    throw ValueError(message.str());
  }
  for (auto& [destination, from] : copies)
    std::copy(from.data(), from.data() + from.numel(), destination.data());
}

void load_state(Module& module, const NamedTensors& tensors, const std::string& source) {
  load_named(module.state(), tensors, source, module.type_name());
}

NamedTensors strip_prefix(const NamedTensors& tensors, const std::string& prefix) {
  NamedTensors out;
  for (const auto& [name, t] : tensors)
    if (name.compare(0, prefix.size(), prefix) == 0)
      out.emplace_back(name.substr(prefix.size()), t);
  return out;
}

}  // namespace vqgrasp::nn
