// The model factory: name + JSON options -> model, through the registry.
#include "vqgrasp/models/factory.hpp"

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {

std::shared_ptr<Model> make_model(const std::string& name, const std::string& options_json,
                                  std::uint64_t seed) {
  const ModelEntry* entry = find_model(name);
  if (!entry)
    throw ValueError("unknown model '" + name + "' (known: " + join_names(model_names()) + ")");
  Generator gen(seed);
  return entry->make(options_json, gen);
}

}  // namespace vqgrasp::models
