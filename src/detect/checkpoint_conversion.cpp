// Importing PyTorch checkpoints and exporting ONNX files, with the preprocessing metadata.
#include "vqgrasp/detect/checkpoint_conversion.hpp"

#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/onnx_export.hpp"

namespace vqgrasp::detect {

std::shared_ptr<models::GraspModel> import_checkpoint(const std::filesystem::path& torch_file,
                                                      const std::filesystem::path& output,
                                                      const models::TorchImportOptions& options) {
  auto model = models::import_torch_checkpoint(torch_file, options);
  models::CheckpointInfo info;
  info.phase = "imported";
  info.extra = data::preprocessing_metadata(options.model == "grconvnet3"
                                                ? data::skumra_grconvnet_preprocessing()
                                                : data::dougsm_ggcnn_preprocessing());
  info.extra["source"] = torch_file.filename().string();
  models::save_checkpoint(output, *model, info);
  return model;
}

OnnxExport export_onnx_file(const std::filesystem::path& checkpoint,
                            const std::filesystem::path& output, int size) {
  models::CheckpointInfo info;
  const auto model = models::load_model(checkpoint, &info);
  const data::StoredPreprocessing stored =
      data::read_preprocessing(info.extra, checkpoint.string());
  if (size == 0) size = stored.input_size.value_or(300);
  std::vector<std::pair<std::string, std::string>> metadata = {{"model", model->name()},
                                                               {"options", model->options_json()}};
  for (const char* key : {"input", "crop_size", "input_size", "width_scale", "normalisation",
                          data::kWidthCalibrationKey})
    if (const auto it = info.extra.find(key); it != info.extra.end())
      metadata.emplace_back(key, it->second);
  OnnxExport result{model->name(), {1, model->input_channels(), size, size}};
  models::export_onnx(*model, result.input_shape, output, metadata);
  return result;
}

}  // namespace vqgrasp::detect
