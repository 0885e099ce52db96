// The released PyTorch networks as vqgrasp models: options from the shapes, names checked one by
// one.
#include "vqgrasp/models/torch_import.hpp"

#include <nlohmann/json.hpp>

#include "vqgrasp/io/torch_checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/nn/state_dict.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
const Tensor* find(const io::NamedTensors& tensors, const std::string& name) {
  for (const auto& [n, t] : tensors)
    if (n == name) return &t;
  return nullptr;
}

std::int64_t dim(const io::NamedTensors& tensors, const std::string& name, std::size_t d,
                 const std::string& source) {
  const Tensor* t = find(tensors, name);
  if (!t || t->shape().size() <= d)
    throw ValueError(source + ": not a PyTorch checkpoint of this model (no " + name + ")");
  return t->shape()[d];
}

// The model options that give the state dict's shapes.
nlohmann::json options_from(const io::NamedTensors& t, const TorchImportOptions& o,
                            const std::string& source) {
  if (o.model == "ggcnn")
    return {{"input_channels", dim(t, "conv1.weight", 1, source)},
            {"filters",
             {dim(t, "conv1.weight", 0, source), dim(t, "conv2.weight", 0, source),
              dim(t, "conv3.weight", 0, source), dim(t, "convt1.weight", 1, source),
              dim(t, "convt2.weight", 1, source), dim(t, "convt3.weight", 1, source)}}};
  if (o.model == "grconvnet3")
    // The dropout probability is not in the file; skumra's training default.
    return {{"input_channels", dim(t, "conv1.weight", 1, source)},
            {"channels", dim(t, "conv1.weight", 0, source)},
            {"dropout", 0.1}};
  if (o.model != "ggcnn2")
    throw ValueError("import: '" + o.model +
                     "' is not a released network this reads (ggcnn, ggcnn2, grconvnet3)");
  // Released: bilinear upsampling before convs features.15 and .18; the variant with transposed
  // convolutions has them at features.14 and .16.
  const bool bilinear = find(t, "features.15.weight") != nullptr;
  const std::string up = bilinear ? "features.15.weight" : "features.14.weight";
  return {{"input_channels", dim(t, "features.0.weight", 1, source)},
          {"filters",
           {dim(t, "features.0.weight", 0, source), dim(t, "features.5.weight", 0, source),
            dim(t, "features.10.weight", 0, source), dim(t, up, bilinear ? 0 : 1, source)}},
          {"dilations", o.dilations},
          {"upsampling", bilinear ? "bilinear" : "transposed"}};
}
}  // namespace

std::shared_ptr<GraspModel> import_torch_checkpoint(const std::filesystem::path& file,
                                                    const TorchImportOptions& options) {
  const io::TorchCheckpoint checkpoint = io::read_torch_checkpoint(file);
  io::NamedTensors tensors;
  for (const auto& [name, t] : checkpoint.tensors)
    tensors.emplace_back(name.rfind("module.", 0) == 0 ? name.substr(7) : name, t);
  const std::string source = file.string();
  auto model = std::dynamic_pointer_cast<GraspModel>(
      make_model(options.model, options_from(tensors, options, source).dump()));
  nn::load_state(*model, tensors, source);
  return model;
}

}  // namespace vqgrasp::models
