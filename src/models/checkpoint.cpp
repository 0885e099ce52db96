// Model checkpoints over io::safetensors: metadata encoding, version checks, state loading.
#include "vqgrasp/models/checkpoint.hpp"

#include <nlohmann/json.hpp>

#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/nn/state_dict.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/version.hpp"

namespace vqgrasp::models {
namespace {
using nlohmann::json;
const std::string kOptimizerPrefix = "optimizer.";

std::string file_name(const std::filesystem::path& path) {
  return path.string();
}

std::map<std::string, std::string> encode(const CheckpointInfo& info) {
  std::map<std::string, std::string> m = info.extra;
  m["format_version"] = std::to_string(kCheckpointFormatVersion);
  m["model"] = info.model;
  m["options"] = info.options;
  m["phase"] = info.phase;
  m["epoch"] = std::to_string(info.epoch);
  m["labelled_ratio"] = json(info.labelled_ratio).dump();
  m["split"] = info.split;
  m["held_out"] = json(info.held_out).dump();
  m["library_version"] = info.library_version;
  if (!info.optimizer.empty()) {
    m["optimizer"] = info.optimizer;
    m["optimizer_options"] = info.optimizer_options;
  }
  return m;
}

// Parses metadata value `key` as JSON of the expected kind, with a FileError naming both.
json parse_value(const std::filesystem::path& path, const std::map<std::string, std::string>& m,
                 const std::string& key, const char* kind) {
  try {
    return json::parse(m.at(key));
  } catch (const json::exception&) {
    throw FileError(file_name(path),
                    "metadata '" + key + "' is not " + kind + ": '" + m.at(key) + "'");
  }
}

CheckpointInfo decode(const std::filesystem::path& path,
                      const std::map<std::string, std::string>& metadata) {
  CheckpointInfo info;
  std::map<std::string, std::string> m = metadata;
  if (!m.count("format_version")) {
    info.format_version = 0;  // bare weights
    info.extra = m;
    return info;
  }
  const json version = parse_value(path, m, "format_version", "an integer");
  if (!version.is_number_integer())
    throw FileError(file_name(path),
                    "metadata 'format_version' is not an integer: '" + m["format_version"] + "'");
  info.format_version = version.get<int>();
  if (info.format_version < 1 || info.format_version > kCheckpointFormatVersion)
    throw FileError(file_name(path), "checkpoint format version " +
                                         std::to_string(info.format_version) +
                                         " is not supported (this vqgrasp reads versions 0 to " +
                                         std::to_string(kCheckpointFormatVersion) + ")");
  const auto take = [&](const std::string& key, std::string& out) {
    if (m.count(key)) out = m[key], m.erase(key);
  };
  const auto take_json = [&](const std::string& key, const char* kind, auto check) -> json {
    if (!m.count(key)) return json();
    json j = parse_value(path, m, key, kind);
    if (!check(j))
      throw FileError(file_name(path),
                      "metadata '" + key + "' is not " + kind + ": '" + m[key] + "'");
    m.erase(key);
    return j;
  };
  m.erase("format_version");
  take("model", info.model);
  take("options", info.options);
  take("phase", info.phase);
  take("split", info.split);
  take("library_version", info.library_version);
  take("optimizer", info.optimizer);
  take("optimizer_options", info.optimizer_options);
  const json epoch =
      take_json("epoch", "an integer", [](const json& j) { return j.is_number_integer(); });
  if (!epoch.is_null()) info.epoch = epoch.get<std::int64_t>();
  const json ratio =
      take_json("labelled_ratio", "a number", [](const json& j) { return j.is_number(); });
  if (!ratio.is_null()) info.labelled_ratio = ratio.get<double>();
  const json held_out = take_json("held_out", "a JSON array of strings", [](const json& j) {
    if (!j.is_array()) return false;
    for (const json& id : j)
      if (!id.is_string()) return false;
    return true;
  });
  if (!held_out.is_null()) info.held_out = held_out.get<std::vector<std::string>>();
  info.extra = m;
  return info;
}

CheckpointInfo load_into(const std::filesystem::path& path, const io::SafetensorsContents& file,
                         Model& model, optim::Optimizer* optimizer) {
  CheckpointInfo info = decode(path, file.metadata);
  if (!info.model.empty() && info.model != model.name())
    throw ValueError(file_name(path) + ": holds a '" + info.model + "' model, not a '" +
                     model.name() + "'");
  nn::NamedTensors weights;
  for (const auto& [name, t] : file.tensors)
    if (name.compare(0, kOptimizerPrefix.size(), kOptimizerPrefix) != 0)
      weights.emplace_back(name, t);
  nn::load_state(model, weights, file_name(path));
  if (optimizer) {
    if (info.optimizer != optimizer->name())
      throw ValueError(file_name(path) + ": holds " +
                       (info.optimizer.empty() ? std::string("no optimiser state")
                                               : "'" + info.optimizer + "' optimiser state") +
                       ", not '" + optimizer->name() + "'");
    optimizer->load_state(nn::strip_prefix(file.tensors, kOptimizerPrefix), file_name(path));
  }
  return info;
}
}  // namespace

void save_checkpoint(const std::filesystem::path& path, const Model& model, CheckpointInfo info,
                     const optim::Optimizer* optimizer) {
  info.model = model.name();
  info.options = model.options_json();
  info.library_version = kVersion;
  nn::NamedTensors tensors = model.state();
  info.optimizer.clear();
  if (optimizer) {
    info.optimizer = optimizer->name();
    info.optimizer_options = optimizer->options_json();
    for (const auto& [name, t] : optimizer->state())
      tensors.emplace_back(kOptimizerPrefix + name, t);
  }
  io::save_safetensors(path, tensors, encode(info));
}

CheckpointInfo read_checkpoint_info(const std::filesystem::path& path) {
  return decode(path, io::load_safetensors(path).metadata);
}

CheckpointInfo load_checkpoint(const std::filesystem::path& path, Model& model,
                               optim::Optimizer* optimizer) {
  return load_into(path, io::load_safetensors(path), model, optimizer);
}

std::shared_ptr<Model> load_model(const std::filesystem::path& path, CheckpointInfo* info) {
  const io::SafetensorsContents file = io::load_safetensors(path);
  const CheckpointInfo found = decode(path, file.metadata);
  if (found.model.empty())
    throw FileError(file_name(path),
                    "names no model (metadata 'model'); build the model and "
                    "call load_checkpoint instead");
  std::shared_ptr<Model> model = make_model(found.model, found.options);
  const CheckpointInfo loaded = load_into(path, file, *model, nullptr);
  if (info) *info = loaded;
  return model;
}

}  // namespace vqgrasp::models
