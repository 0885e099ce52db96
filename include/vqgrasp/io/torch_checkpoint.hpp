// PyTorch checkpoint files (torch.save) read without PyTorch and without running any of their
// code: both of torch's formats, the legacy stream (magic number, protocol, system info, the
// object's pickle, its storage keys, then each storage's raw data) and the zip archive of torch
// 1.6 and later (<name>/data.pkl and one stored, uncompressed entry <name>/data/<key> per
// storage). The object may be a state dict (an OrderedDict of tensors, also under a "state_dict"
// or "model" key) or a whole pickled nn.Module, whose parameters and buffers are collected under
// their dotted names from the modules' recorded state (_parameters, _buffers, _modules), without
// its classes. Every tensor comes back as float32 (integer buffers such as
// num_batches_tracked converted); a strided view is gathered from its storage.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vqgrasp/io/safetensors.hpp"

namespace vqgrasp::io {

struct TorchCheckpoint {
  std::string format;  ///< "legacy" or "zip"
  /// "state_dict", or for a pickled module the root module's class ("inference.models.
  /// grconvnet3.GenerativeResnet"), recorded and never imported.
  std::string root;
  NamedTensors tensors;  ///< in the file's order, dotted names as PyTorch's state_dict()
  /// Each tensor's storage type as the file names it ("torch.FloatStorage"), by position.
  std::vector<std::string> storage_types;
};

/// Reads `path`. FileError naming the file and what is wrong for anything else: not a torch
/// file, a truncated or inconsistent one, a compressed zip entry, a call the pickle asks for
/// that is not one of torch's rebuilders, a view outside its storage, no tensors.
TorchCheckpoint read_torch_checkpoint(const std::filesystem::path& path);

/// The same from bytes in memory (for the fuzzer); `source` names them in errors.
TorchCheckpoint parse_torch_checkpoint(const std::string& bytes, const std::string& source);

}  // namespace vqgrasp::io
