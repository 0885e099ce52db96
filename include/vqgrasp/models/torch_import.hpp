// A network of a PyTorch checkpoint as a vqgrasp model: dougsm/ggcnn's GG-CNN and GG-CNN2 state
// dicts and skumra/robotic-grasping's pickled GR-ConvNet3 module (io/torch_checkpoint.hpp reads
// them, no PyTorch needed). The model options are read off the weight shapes and layer names
// (GG-CNN2 upsampling bilinearly, as released, or with transposed convolutions; GR-ConvNet3's
// channel_size); a DataParallel "module." prefix is dropped; every name and shape, batch-norm
// statistics included, must match the model exactly.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "vqgrasp/models/model.hpp"

namespace vqgrasp::models {

struct TorchImportOptions {
  std::string model = "ggcnn2";                    ///< ggcnn, ggcnn2 or grconvnet3
  std::array<std::int64_t, 2> dilations = {2, 4};  ///< GGCNN2's, not stored in the weights
};

/// The model in `file`. FileError naming the file when it cannot be read; ValueError naming the
/// file with every missing and unexpected name (or shape) when it does not hold that model.
std::shared_ptr<GraspModel> import_torch_checkpoint(const std::filesystem::path& file,
                                                    const TorchImportOptions& options);

}  // namespace vqgrasp::models
