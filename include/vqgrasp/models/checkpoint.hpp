// Model checkpoints: a safetensors file (see docs/checkpoint_format.md) holding a model's
// parameters and buffers under their dotted names, optionally an optimiser's state under
// "optimizer.<parameter>.<slot>", and metadata (strings; structured values as JSON): format
// version, model name and options, training phase, epoch, labelled ratio, split definition,
// held-out sample ids, library version. Written to a temporary file and renamed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/optim/optimizer.hpp"

namespace vqgrasp::models {

/// The format this library writes. Version 0 is a bare safetensors file of weights with no
/// "format_version" metadata (what other tools write); both load. Newer versions are refused.
inline constexpr int kCheckpointFormatVersion = 1;

struct CheckpointInfo {
  int format_version = kCheckpointFormatVersion;  ///< as read (save always writes the current)
  std::string model;                              ///< factory name ("" in a bare weights file)
  std::string options = "{}";                     ///< model options, a JSON object
  std::string phase;  ///< e.g. "pretrain" (phase 1) or "grasp" (phase 2)
  std::int64_t epoch = 0;
  double labelled_ratio = 1.0;
  std::string split = "{}";           ///< the split definition, a JSON object
  std::vector<std::string> held_out;  ///< held-out sample ids
  std::string library_version;        ///< filled in by save_checkpoint
  std::string optimizer;              ///< optimiser name, "" when no state is stored
  std::string optimizer_options = "{}";
  std::map<std::string, std::string> extra;  ///< any other metadata, kept as is
};

/// Writes `model`'s state (and `optimizer`'s, if given) with `info` as metadata; `info`'s model,
/// options, library version and optimiser fields are filled in from the objects.
void save_checkpoint(const std::filesystem::path& path, const Model& model, CheckpointInfo info,
                     const optim::Optimizer* optimizer = nullptr);

/// The metadata of a checkpoint. FileError naming the file on a corrupt file, a bad metadata
/// value or an unsupported format version.
CheckpointInfo read_checkpoint_info(const std::filesystem::path& path);

/// Loads weights into `model` (and state into `optimizer`, if given). The file's model name
/// (when present) must be model.name(); names and shapes must match exactly, else ValueError
/// naming the file and listing every mismatch. Returns the metadata.
CheckpointInfo load_checkpoint(const std::filesystem::path& path, Model& model,
                               optim::Optimizer* optimizer = nullptr);

/// Builds the model the checkpoint names (make_model with its options) and loads it.
std::shared_ptr<Model> load_model(const std::filesystem::path& path,
                                  CheckpointInfo* info = nullptr);

}  // namespace vqgrasp::models
