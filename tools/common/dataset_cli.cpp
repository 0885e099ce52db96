// --dataset and --jacquard-depth, and opening a dataset folder with them.
#include "dataset_cli.hpp"

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::tools {

std::vector<CLI::Option*> add_dataset_options(CLI::App& app, DatasetArgs& args) {
  return {app.add_option("--dataset", args.kind,
                         "cornell or jacquard (default: detected from the folder's layout)")
              ->check(CLI::IsMember({"cornell", "jacquard"})),
          app.add_option("--jacquard-depth", args.depth,
                         "Jacquard's depth image: perfect (rendered) or stereo (its -1 holes "
                         "inpainted)")
              ->check(CLI::IsMember({"perfect", "stereo"}))};
}

data::DatasetOptions dataset_options(const DatasetArgs& args) {
  data::DatasetOptions options;
  try {
    if (!args.kind.empty()) options.kind = data::parse_dataset_kind(args.kind);
  } catch (const ValueError& e) {
    throw UsageError(std::string("--dataset: ") + e.what());
  }
  if (args.depth != "perfect" && args.depth != "stereo")
    throw UsageError("--jacquard-depth: expected perfect or stereo, got \"" + args.depth + "\"");
  options.jacquard_depth =
      args.depth == "stereo" ? data::JacquardDepth::kStereo : data::JacquardDepth::kPerfect;
  return options;
}

data::GraspDataset open_dataset(const std::filesystem::path& dir, const DatasetArgs& args) {
  data::GraspDataset dataset(dir, dataset_options(args));
  if (dataset.size() == 0)
    throw FileError(dir.string(), "no " + data::to_string(dataset.kind()) + " samples found");
  return dataset;
}

}  // namespace vqgrasp::tools
