// The options every tool that reads a dataset folder shares: --dataset (cornell or jacquard;
// detected from the folder when not given) and --jacquard-depth (perfect or stereo), and the
// opening of the folder with them. The choice of reader itself is data::GraspDataset's.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"

namespace vqgrasp::tools {

struct DatasetArgs {
  std::string kind;               ///< "" (detect), "cornell" or "jacquard"
  std::string depth = "perfect";  ///< Jacquard's depth image: "perfect" or "stereo"
};

/// Adds --dataset and --jacquard-depth to `app` and returns them.
std::vector<CLI::Option*> add_dataset_options(CLI::App& app, DatasetArgs& args);

/// The options the arguments name (UsageError for a bad value).
data::DatasetOptions dataset_options(const DatasetArgs& args);

/// Opens `dir` with the arguments' options; FileError naming `dir` when it holds no sample.
data::GraspDataset open_dataset(const std::filesystem::path& dir, const DatasetArgs& args);

}  // namespace vqgrasp::tools
