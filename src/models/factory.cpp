// The model factory: name + JSON options -> model.
#include "vqgrasp/models/factory.hpp"

#include "options_json.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/models/cascade.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
using nlohmann::json;

std::shared_ptr<GraspModel> make_grasp(const std::string& name, const json& j, Generator& gen) {
  if (name == "ggcnn") return std::make_shared<GGCNN>(ggcnn_options(j, "ggcnn options"), gen);
  return std::make_shared<GGCNN2>(ggcnn2_options(j, "ggcnn2 options"), gen);
}
}  // namespace

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names = {"ggcnn", "ggcnn2", "vqvae", "rggcnn", "rggcnn2"};
  return names;
}

std::shared_ptr<Model> make_model(const std::string& name, const std::string& options_json,
                                  std::uint64_t seed) {
  json j;
  try {
    j = json::parse(options_json.empty() ? "{}" : options_json);
  } catch (const json::exception& e) {
    throw ValueError("options for model '" + name + "' are not valid JSON: " + e.what());
  }
  Generator gen(seed);
  if (name == "ggcnn" || name == "ggcnn2") return make_grasp(name, j, gen);
  if (name == "vqvae") return std::make_shared<VQVAE>(vqvae_options(j, "vqvae options"), gen);
  if (name == "rggcnn" || name == "rggcnn2") {
    const std::string grasp = name.substr(1);
    check_keys(j, {"vqvae", grasp}, name + " options");
    const VQVAEOptions vqvae = vqvae_options(j.value("vqvae", json::object()), "vqvae options");
    return std::make_shared<Cascade>(vqvae, make_grasp(grasp, j.value(grasp, json::object()), gen),
                                     gen);
  }
  std::string known;
  for (const std::string& n : model_names()) known += (known.empty() ? "" : ", ") + n;
  throw ValueError("unknown model '" + name + "' (known: " + known + ")");
}

}  // namespace vqgrasp::models
