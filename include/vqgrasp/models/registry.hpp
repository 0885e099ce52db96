// The one list of models: each model's factory name, what kind of model it is and how it is built.
// make_model, the trainer, the tools and the detector ask it instead of naming models themselves.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/models/model.hpp"

namespace vqgrasp::models {

struct ModelEntry {
  std::string name;             ///< "ggcnn", "ggcnn2", "grconvnet3", "vqvae", "rggcnn", "rggcnn2"
  bool is_grasp_model = false;  ///< a GraspModel: predicts the four grasp maps
  /// A cascade's grasp network ("ggcnn2" for rggcnn2), whose options sit beside "vqvae" in the
  /// cascade's options; empty for the other models.
  std::string cascade_grasp_network;
  /// Builds the model from its options (a JSON object as text) with `gen`; ValueError naming a
  /// malformed or unknown option.
  std::shared_ptr<Model> (*make)(const std::string& options_json, Generator& gen) = nullptr;

  /// A cascade, whose VQ-VAE trains first (phase 1).
  bool has_pretraining() const { return !cascade_grasp_network.empty(); }
};

/// Every model, in the order ggcnn, ggcnn2, grconvnet3, vqvae, rggcnn, rggcnn2.
const std::vector<ModelEntry>& model_registry();

/// The entry named `name`, or nullptr.
const ModelEntry* find_model(const std::string& name);

/// The names of the registry, in order; only the grasp models when `grasp_only`.
std::vector<std::string> model_names(bool grasp_only = false);

/// "a, b, c", or "a, b or c" with last_separator " or ".
std::string join_names(const std::vector<std::string>& names,
                       const std::string& last_separator = ", ");

}  // namespace vqgrasp::models
