// The model registry: names, kinds and factories of the six models.
#include "vqgrasp/models/registry.hpp"

#include "../nn/json_options.hpp"
#include "options_json.hpp"
#include "vqgrasp/models/cascade.hpp"

namespace vqgrasp::models {
namespace {
using nlohmann::json;

json parse(const std::string& name, const std::string& options_json) {
  return detail::parse_options(options_json, "options for model '" + name + "'");
}

std::shared_ptr<GraspModel> make_ggcnn(const json& j, Generator& gen) {
  return std::make_shared<GGCNN>(ggcnn_options(j, "ggcnn options"), gen);
}

std::shared_ptr<GraspModel> make_ggcnn2(const json& j, Generator& gen) {
  return std::make_shared<GGCNN2>(ggcnn2_options(j, "ggcnn2 options"), gen);
}

using GraspFactory = std::shared_ptr<GraspModel> (*)(const json&, Generator&);

/// RGGCNN or RGGCNN2: a VQ-VAE and the grasp network `grasp` made by `make_grasp`.
std::shared_ptr<Model> make_cascade(const std::string& grasp, GraspFactory make_grasp,
                                    const std::string& options_json, Generator& gen) {
  const std::string name = "r" + grasp;
  const json j = parse(name, options_json);
  detail::check_keys(j, {"vqvae", grasp}, name + " options");
  const VQVAEOptions vqvae = vqvae_options(j.value("vqvae", json::object()), "vqvae options");
  return std::make_shared<Cascade>(vqvae, make_grasp(j.value(grasp, json::object()), gen), gen);
}
}  // namespace

const std::vector<ModelEntry>& model_registry() {
  static const std::vector<ModelEntry> registry = {
      {"ggcnn", true, "",
       [](const std::string& o, Generator& gen) -> std::shared_ptr<Model> {
         return make_ggcnn(parse("ggcnn", o), gen);
       }},
      {"ggcnn2", true, "",
       [](const std::string& o, Generator& gen) -> std::shared_ptr<Model> {
         return make_ggcnn2(parse("ggcnn2", o), gen);
       }},
      {"grconvnet3", true, "",
       [](const std::string& o, Generator& gen) -> std::shared_ptr<Model> {
         return std::make_shared<GRConvNet3>(
             grconvnet3_options(parse("grconvnet3", o), "grconvnet3 options"), gen);
       }},
      {"vqvae", false, "",
       [](const std::string& o, Generator& gen) -> std::shared_ptr<Model> {
         return std::make_shared<VQVAE>(vqvae_options(parse("vqvae", o), "vqvae options"), gen);
       }},
      {"rggcnn", true, "ggcnn",
       [](const std::string& o, Generator& gen) {
         return make_cascade("ggcnn", make_ggcnn, o, gen);
       }},
      {"rggcnn2", true, "ggcnn2",
       [](const std::string& o, Generator& gen) {
         return make_cascade("ggcnn2", make_ggcnn2, o, gen);
       }},
  };
  return registry;
}

const ModelEntry* find_model(const std::string& name) {
  for (const ModelEntry& entry : model_registry())
    if (entry.name == name) return &entry;
  return nullptr;
}

std::vector<std::string> model_names(bool grasp_only) {
  std::vector<std::string> names;
  for (const ModelEntry& entry : model_registry())
    if (!grasp_only || entry.is_grasp_model) names.push_back(entry.name);
  return names;
}

std::string join_names(const std::vector<std::string>& names, const std::string& last_separator) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? last_separator : ", ";
    text += names[i];
  }
  return text;
}

}  // namespace vqgrasp::models
