// Fuzz target: the JSON options a checkpoint or a command line hands to the factories. The first
// byte picks the reader (a model of the registry, an optimiser, or the training options), the
// rest is the JSON text.
#include <string>

#include "fuzz_input.hpp"
#include "vqgrasp/core/tensor.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/optim/factory.hpp"
#include "vqgrasp/train/options_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::vector<std::string> models = vqgrasp::models::model_names();
  const std::size_t choice = data[0] % (models.size() + 3);
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] {
    if (choice < models.size()) {
      vqgrasp::models::make_model(models[choice], text);
    } else if (choice < models.size() + 2) {
      const vqgrasp::Tensor weight = vqgrasp::Tensor::zeros({2, 3}, true);
      vqgrasp::optim::make_optimizer(choice == models.size() ? "adam" : "sgd", {{"weight", weight}},
                                     text);
    } else {
      vqgrasp::train::options_from_json(text, "fuzz input");
    }
  });
  return 0;
}
