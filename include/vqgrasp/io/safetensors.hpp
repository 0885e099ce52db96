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
  NamedTensors tensors;                       ///< in the order of the file's header, as float32
  std::map<std::string, std::string> dtypes;  ///< each tensor's dtype in the file: F32, F64, ...
  std::map<std::string, std::string> metadata;

  /// The tensor called `name`; FileError-free lookup returning an undefined tensor when absent.
  Tensor find(const std::string& name) const;
};

/// Writes `tensors` (unique names) and `metadata` to `path` through a temporary file in the same
/// folder that is renamed over `path` only when complete. Throws FileError naming the path.
void save_safetensors(const std::filesystem::path& path, const NamedTensors& tensors,
                      const std::map<std::string, std::string>& metadata = {});

/// Reads a safetensors file whose tensors are stored in one of `accepted_dtypes` (of F32, F64,
/// F16 and BF16; all are converted to float32 and the stored dtype is kept in `dtypes`). A
/// truncated or corrupted file, a dtype not accepted, a shape larger than the file's data, or
/// overlapping or out-of-range data offsets give a FileError naming the file and what is wrong;
/// nothing larger than the file is allocated. (A little-endian host is required at build time.)
SafetensorsContents load_safetensors(const std::filesystem::path& path,
                                     const std::vector<std::string>& accepted_dtypes = {
                                         "F32", "F64", "F16", "BF16"});

}  // namespace vqgrasp::io
