// Model options <-> JSON.
#include "options_json.hpp"

#include "../nn/json_options.hpp"

namespace vqgrasp::models {
namespace {
using detail::read_option;
using detail::read_size_option;
using nlohmann::json;

// Bounds of what an options file may ask for (far above any model of the paper's, far below
// what would exhaust memory while the weights are drawn).
constexpr std::int64_t kMaxInputChannels = 64;
constexpr std::int64_t kMaxChannels = 1024;
constexpr std::int64_t kMaxDilation = 64;
constexpr std::int64_t kMaxResidualBlocks = 16;
constexpr std::int64_t kMaxCodes = 16384;

const char* upsampling_name(GGCNN2Upsampling u) {
  return u == GGCNN2Upsampling::kBilinear ? "bilinear" : "transposed";
}
}  // namespace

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
          {"epsilon", q.epsilon},
          {"restart_after", q.restart_after}};
}

GGCNNOptions ggcnn_options(const json& j, const std::string& what) {
  detail::check_keys(j, {"input_channels", "filters"}, what);
  GGCNNOptions o;
  read_size_option(j, "input_channels", o.input_channels, 1, kMaxInputChannels, what);
  read_size_option(j, "filters", o.filters, 1, kMaxChannels, what);
  return o;
}

GGCNN2Options ggcnn2_options(const json& j, const std::string& what) {
  detail::check_keys(j, {"input_channels", "filters", "dilations", "upsampling"}, what);
  GGCNN2Options o;
  read_size_option(j, "input_channels", o.input_channels, 1, kMaxInputChannels, what);
  read_size_option(j, "filters", o.filters, 1, kMaxChannels, what);
  read_size_option(j, "dilations", o.dilations, 1, kMaxDilation, what);
  std::string upsampling = upsampling_name(o.upsampling);
  read_option(j, "upsampling", upsampling, what);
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
  detail::check_keys(
      j,
      {"input_channels", "hidden_channels", "residual_hidden_channels", "residual_blocks",
       "num_codes", "code_dim", "commitment_cost", "ema", "decay", "epsilon", "restart_after"},
      what);
  VQVAEOptions o;
  nn::VectorQuantizerOptions& q = o.quantizer;
  read_size_option(j, "input_channels", o.input_channels, 1, kMaxInputChannels, what);
  read_size_option(j, "hidden_channels", o.hidden_channels, 1, kMaxChannels, what);
  read_size_option(j, "residual_hidden_channels", o.residual_hidden_channels, 1, kMaxChannels,
                   what);
  read_size_option(j, "residual_blocks", o.residual_blocks, 0, kMaxResidualBlocks, what);
  read_size_option(j, "num_codes", q.num_codes, 1, kMaxCodes, what);
  read_size_option(j, "code_dim", q.code_dim, 1, kMaxChannels, what);
  read_option(j, "commitment_cost", q.commitment_cost, what);
  read_option(j, "ema", q.ema, what);
  read_option(j, "decay", q.decay, what);
  read_option(j, "epsilon", q.epsilon, what);
  read_option(j, "restart_after", q.restart_after, what);
  return o;
}

json to_json(const GRConvNet3Options& o) {
  return {{"input_channels", o.input_channels}, {"channels", o.channels}, {"dropout", o.dropout}};
}

GRConvNet3Options grconvnet3_options(const json& j, const std::string& what) {
  detail::check_keys(j, {"input_channels", "channels", "dropout"}, what);
  GRConvNet3Options o;
  read_size_option(j, "input_channels", o.input_channels, 1, kMaxInputChannels, what);
  // The residual blocks have 4 x channels.
  read_size_option(j, "channels", o.channels, 1, kMaxChannels / 4, what);
  read_option(j, "dropout", o.dropout, what);
  if (!(o.dropout >= 0.0 && o.dropout < 1.0))
    throw ValueError(what + ": dropout must be in [0, 1), not " + std::to_string(o.dropout));
  return o;
}

}  // namespace vqgrasp::models
