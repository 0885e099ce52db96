// What a training run reports: its loss history as JSON, the loss curves as a PNG chart and the
// one-object summary train_rggcnn2 prints with --json.
#pragma once

#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

/// {"epochs": [{"phase", "epoch", "mean_loss", "images", "seconds", "train_seconds",
///   "allreduce_seconds",
///   "metrics": {name: mean}}, ...],
///  "phases": {phase: {"epochs", "images", "seconds", "train_seconds", "images_per_second"}}}
/// (images per second of the training steps alone); compact when indent < 0.
std::string history_json(const std::vector<EpochRecord>& history, int indent = -1);

/// The epochs of a history_json text. FileError naming `source` when it is not one.
std::vector<EpochRecord> history_from_json(const std::string& text, const std::string& source);

/// The mean loss per epoch of each phase (log scale), titled with the model and labelled ratio,
/// and below it, when phase 2 was validated, the validation accuracy with its 95% interval, the
/// two plots lined up (`plots`, when given, receives where each went in the image).
cv::Mat draw_loss_chart(const std::vector<EpochRecord>& history, const std::string& model,
                        double labelled_ratio, std::vector<cv::Rect>* plots = nullptr);
/// draw_loss_chart as a PNG; FileError naming the path when it cannot be written.
void save_loss_chart(const std::filesystem::path& path, const std::vector<EpochRecord>& history,
                     const std::string& model, double labelled_ratio);

/// {"checkpoint", "model", "labelled_ratio", "labelled_images", "unlabelled_images",
///  "held_out_images", "labelled_names", "unlabelled_names", "validation_names", "history"},
/// compact; the names are those of `dataset`'s samples (Sample::name), so that another program
/// can train and validate on the same images.
std::string run_summary_json(const TrainingRun& run, const TrainOptions& options,
                             const data::GraspDataset& dataset,
                             const std::filesystem::path& checkpoint, std::size_t held_out_images);

}  // namespace vqgrasp::train
