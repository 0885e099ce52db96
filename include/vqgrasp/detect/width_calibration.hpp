// The width calibration: the factor on a checkpoint's width scale that brings the median ratio of
// detected to true opening on labelled images to 1. GGCNN-style width heads predict openings
// about 1.3-1.8 times too wide (docs/accuracy.md §12, §18); training measures the factor on its
// validation images (never trained on: a net trained to convergence fits its training images'
// widths, and a factor measured there shrinks its rectangles on others) and stores it in
// best.safetensors and last.safetensors ("width_calibration"), and the detector multiplies the
// width scale by it.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/detect/evaluation.hpp"

namespace vqgrasp::detect {

/// The fewest images with a detection that training measures a calibration from: with fewer (a
/// real fold's 9 validation images gave factors 30 % off, docs/accuracy.md §18) it stores none.
inline constexpr std::size_t kMinCalibrationImages = 20;

/// `used` (the calibration `evaluation` was scored with) over its median opening ratio; nothing
/// when fewer than `min_images` images (at least one) had a detection.
std::optional<double> width_calibration(const Evaluation& evaluation, double used = 1,
                                        std::size_t min_images = 1);

/// Scores `images` with `checkpoint`'s widths uncalibrated and returns width_calibration of that.
std::optional<double> measure_width_calibration(const std::filesystem::path& checkpoint,
                                                const data::GraspDataset& dataset,
                                                const std::vector<std::size_t>& images,
                                                std::size_t min_images = 1);

/// Writes `checkpoint` to `out` (atomically; it may be the same file) with its metadata
/// "width_calibration" set to `calibration`.
void write_width_calibration(const std::filesystem::path& checkpoint, double calibration,
                             const std::filesystem::path& out);

}  // namespace vqgrasp::detect
