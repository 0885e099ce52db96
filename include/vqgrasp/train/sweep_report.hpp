// The ratio sweep's report, the paper's Table 1 beside the measured one: table1.md (accuracy
// with its Wilson 95 % interval, or mean ± sd over seeds, the paper's figure beside each cell,
// wall time per cell), table1.json (every cell and the summary) and table1.png (accuracy against
// the labelled ratio, one line per model with error bars, the paper's points as markers).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "vqgrasp/train/ratio_sweep.hpp"

namespace vqgrasp::train {

/// The accuracy (%) the paper reports for `model` at `ratio`, when it gives one per ratio
/// (RGGCNN2 at 0.1, 0.3, 0.5, 0.7, 0.9).
std::optional<double> paper_accuracy(const std::string& model, double ratio);

/// What the report says about where the numbers come from.
struct SweepContext {
  std::string data;  ///< the dataset folder
  std::string split;
  std::size_t train_images = 0, test_images = 0;
};

/// Mean and sample standard deviation (0 for one seed) of a model's accuracy at a ratio.
struct SweepSummary {
  std::string model;
  double ratio = 0;
  std::size_t seeds = 0;
  double mean = 0, sd = 0;
};
std::vector<SweepSummary> summarise_sweep(const SweepResult& result);

/// Writes table1.md, table1.json and table1.png into `out` (atomically; FileError naming the
/// file when one cannot be written).
void write_sweep_report(const std::filesystem::path& out, const SweepResult& result,
                        const SweepOptions& options, const SweepContext& context);

}  // namespace vqgrasp::train
