// Model options <-> JSON.
#include "options_json.hpp"

#include <algorithm>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
using nlohmann::json;

// Reads j[key] into `value` when present, with an error naming the key on a wrong type.
template <typename T>
void read(const json& j, const char* key, T& value, const std::string& what) {
  if (!j.contains(key)) return;
  try {
    value = j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw ValueError(what + ": option '" + key + "' has the wrong type (" + e.what() + ")");
  }
}

const char* upsampling_name(GGCNN2Upsampling u) {
  return u == GGCNN2Upsampling::kBilinear ? "bilinear" : "transposed";
}
}  // namespace

void check_keys(const json& j, const std::vector<std::string>& allowed, const std::string& what) {
  if (!j.is_object()) throw ValueError(what + " must be a JSON object, not " + j.dump());
  for (const auto& item : j.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      throw ValueError(what + ": unknown option '" + item.key() + "'");
}

json to_json(const GGCNNOptions& o) {
  return {{"input_channels", o.input_channels}, {"filters", o.filters}};
}

json to_json(const GGCNN2Options& o) {
  return {{"input_channels", o.input_channels},
          {"filters", o.filters},
          {"dilations", o.dilations},
          {"upsampling", upsampling_name(o.upsampling)}};
}

json to_json(const VQVAEOptions& o) {
  const nn::VectorQuantizerOptions& q = o.quantizer;
  return {{"input_channels", o.input_channels},
          {"hidden_channels", o.hidden_channels},
          {"residual_hidden_channels", o.residual_hidden_channels},
          {"residual_blocks", o.residual_blocks},
          {"num_codes", q.num_codes},
          {"code_dim", q.code_dim},
          {"commitment_cost", q.commitment_cost},
          {"ema", q.ema},
          {"decay", q.decay},
          {"epsilon", q.epsilon}};
}

GGCNNOptions ggcnn_options(const json& j, const std::string& what) {
  check_keys(j, {"input_channels", "filters"}, what);
  GGCNNOptions o;
  read(j, "input_channels", o.input_channels, what);
  read(j, "filters", o.filters, what);
  return o;
}

GGCNN2Options ggcnn2_options(const json& j, const std::string& what) {
  check_keys(j, {"input_channels", "filters", "dilations", "upsampling"}, what);
  GGCNN2Options o;
  read(j, "input_channels", o.input_channels, what);
  read(j, "filters", o.filters, what);
  read(j, "dilations", o.dilations, what);
  std::string upsampling = upsampling_name(o.upsampling);
  read(j, "upsampling", upsampling, what);
  if (upsampling == "bilinear")
    o.upsampling = GGCNN2Upsampling::kBilinear;
  else if (upsampling == "transposed")
    o.upsampling = GGCNN2Upsampling::kTransposed;
  else
    throw ValueError(what + ": upsampling must be 'bilinear' or 'transposed', not '" + upsampling +
                     "'");
  return o;
}

VQVAEOptions vqvae_options(const json& j, const std::string& what) {
  check_keys(j,
             {"input_channels", "hidden_channels", "residual_hidden_channels", "residual_blocks",
              "num_codes", "code_dim", "commitment_cost", "ema", "decay", "epsilon"},
             what);
  VQVAEOptions o;
  nn::VectorQuantizerOptions& q = o.quantizer;
  read(j, "input_channels", o.input_channels, what);
  read(j, "hidden_channels", o.hidden_channels, what);
  read(j, "residual_hidden_channels", o.residual_hidden_channels, what);
  read(j, "residual_blocks", o.residual_blocks, what);
  read(j, "num_codes", q.num_codes, what);
  read(j, "code_dim", q.code_dim, what);
  read(j, "commitment_cost", q.commitment_cost, what);
  read(j, "ema", q.ema, what);
  read(j, "decay", q.decay, what);
  read(j, "epsilon", q.epsilon, what);
  return o;
}

}  // namespace vqgrasp::models
