// safetensors files: an 8-byte little-endian header length, a JSON header (dtype, shape and byte
// range of each tensor, plus string metadata under "__metadata__"), then raw little-endian data.
// Readable by other tools; vqgrasp writes float32 only and never leaves a half-written file.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::io {

using NamedTensors = std::vector<std::pair<std::string, Tensor>>;

struct SafetensorsContents {
  NamedTensors tensors;  ///< in the order of the file's header
  std::map<std::string, std::string> metadata;

  /// The tensor called `name`; FileError-free lookup returning an undefined tensor when absent.
  Tensor find(const std::string& name) const;
};

/// Writes `tensors` (unique names) and `metadata` to `path` through a temporary file in the same
/// folder that is renamed over `path` only when complete. Throws FileError naming the path.
void save_safetensors(const std::filesystem::path& path, const NamedTensors& tensors,
                      const std::map<std::string, std::string>& metadata = {});

/// Reads a safetensors file with F32 tensors (F64 and F16/BF16 are converted to float32).
/// A truncated or corrupted file, an unknown dtype, or overlapping or out-of-range data offsets
/// give a FileError naming the file and what is wrong.
SafetensorsContents load_safetensors(const std::filesystem::path& path);

}  // namespace vqgrasp::io
