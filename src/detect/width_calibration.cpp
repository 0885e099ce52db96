// The width calibration: measured on labelled images, written into a checkpoint's metadata.
#include "vqgrasp/detect/width_calibration.hpp"

#include <nlohmann/json.hpp>

#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/io/safetensors.hpp"

namespace vqgrasp::detect {

std::optional<double> width_calibration(const Evaluation& evaluation, double used,
                                        std::size_t min_images) {
  const OpeningRatios& ratios = evaluation.opening_ratios;
  if (ratios.images == 0 || ratios.images < min_images || !(ratios.median > 0)) return std::nullopt;
  return used / ratios.median;
}

std::optional<double> measure_width_calibration(const std::filesystem::path& checkpoint,
                                                const data::GraspDataset& dataset,
                                                const std::vector<std::size_t>& images,
                                                std::size_t min_images) {
  DetectorOptions raw_widths;
  raw_widths.width_calibration = 1;
  const GraspDetector detector(checkpoint, raw_widths);
  return width_calibration(evaluate(dataset, images, detector_predictor(detector)), 1, min_images);
}

void write_width_calibration(const std::filesystem::path& checkpoint, double calibration,
                             const std::filesystem::path& out) {
  io::SafetensorsContents file = io::load_safetensors(checkpoint);
  file.metadata[data::kWidthCalibrationKey] = nlohmann::json(calibration).dump();
  io::save_safetensors(out, file.tensors, file.metadata);
}

}  // namespace vqgrasp::detect
