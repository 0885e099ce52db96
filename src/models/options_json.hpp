// Model options <-> JSON (private to src/models): missing keys keep the defaults, unknown keys
// throw ValueError naming the key, so a typo in a config or checkpoint never passes silently.
#pragma once

#include <nlohmann/json.hpp>

#include "vqgrasp/models/ggcnn.hpp"
#include "vqgrasp/models/ggcnn2.hpp"
#include "vqgrasp/models/grconvnet3.hpp"
#include "vqgrasp/models/vqvae.hpp"

namespace vqgrasp::models {

nlohmann::json to_json(const GGCNNOptions& o);
nlohmann::json to_json(const GGCNN2Options& o);
nlohmann::json to_json(const VQVAEOptions& o);
nlohmann::json to_json(const GRConvNet3Options& o);

/// `what` names the object in error messages ("ggcnn2 options").
GGCNNOptions ggcnn_options(const nlohmann::json& j, const std::string& what);
GGCNN2Options ggcnn2_options(const nlohmann::json& j, const std::string& what);
VQVAEOptions vqvae_options(const nlohmann::json& j, const std::string& what);
GRConvNet3Options grconvnet3_options(const nlohmann::json& j, const std::string& what);

}  // namespace vqgrasp::models
