// Checkpoints to and from other frameworks' files, with the preprocessing the detector needs:
// a PyTorch checkpoint of a released network imported as a vqgrasp checkpoint that carries the
// preprocessing it was trained with, and a vqgrasp checkpoint exported as an ONNX file that
// carries its model, options and preprocessing as metadata. import_checkpoint and export_onnx
// are these calls.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/models/torch_import.hpp"

namespace vqgrasp::detect {

/// Imports `torch_file` (models::import_torch_checkpoint) and writes it to `output` with phase
/// "imported", its source file's name and the preprocessing of its authors (GR-ConvNet3:
/// data::skumra_grconvnet_preprocessing, else data::dougsm_ggcnn_preprocessing). Returns the
/// model. The importer's errors pass through; nothing is written then.
std::shared_ptr<models::GraspModel> import_checkpoint(const std::filesystem::path& torch_file,
                                                      const std::filesystem::path& output,
                                                      const models::TorchImportOptions& options);

/// What export_onnx_file wrote.
struct OnnxExport {
  std::string model;                      ///< the model's name
  std::vector<std::int64_t> input_shape;  ///< [1, C, size, size]
};

/// Writes the model of `checkpoint` as an ONNX file at `output` for inputs of `size` x `size`
/// (0: the checkpoint's input size, else 300), with metadata "model", "options" and the
/// checkpoint's preprocessing entries (input, crop_size, input_size, width_scale, normalisation,
/// width_calibration) that it has. FileError naming a file that cannot be read or written.
OnnxExport export_onnx_file(const std::filesystem::path& checkpoint,
                            const std::filesystem::path& output, int size = 0);

}  // namespace vqgrasp::detect
