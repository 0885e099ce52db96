// sweep_ratios: the paper's Table 1 as one command. Models x labelled ratios x seeds on one split
// of one Cornell-format folder (the built-in synthetic set by default); phase 1 once per seed,
// reused by every cascade at every ratio; every cell scored on the split's test images from its
// best-on-validation checkpoint. Writes table1.md, table1.json and table1.png into --out, after
// every cell; run it again with the same --out to resume an interrupted sweep. Under `mpirun -np
// N` (a build with VQG_WITH_MPI) the runs are spread over the ranks and rank 0 writes the table.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "dataset_cli.hpp"
#include "tool_app.hpp"
#include "training_flags.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/ratio_sweep.hpp"
#include "vqgrasp/train/sweep_report.hpp"

namespace {
using namespace vqgrasp;
namespace fs = std::filesystem;

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    if (end > start) names.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return names;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy against the labelled ratio for several models: the paper's Table 1",
               "sweep_ratios"};
  train::SweepOptions sweep;
  tools::TrainingFlags flags;
  std::string data_dir, split, models = "ggcnn2,rggcnn,rggcnn2", ratios = "0.1,0.3,0.5,0.7,0.9",
                               out_dir = "runs/sweep";
  tools::add_training_flags(app, sweep.train, flags);
  app.add_option("--data", data_dir,
                 "Cornell or Jacquard folder (default: the built-in synthetic set)");
  tools::DatasetArgs dataset_args;
  tools::add_dataset_options(app, dataset_args);
  app.add_option("--split", split,
                 "image, object (by folder without z.txt) or kfold:K:I: trains on its training "
                 "part, scores its test part (default: image for Cornell, object for Jacquard)");
  app.add_option("--models", models, "comma-separated models");
  app.add_option("--ratios", ratios, "comma-separated labelled ratios in (0, 1]");
  app.add_option("--seeds", sweep.seeds, "seeds 1..N per cell (mean ± sd when N > 1)")
      ->check(tools::at_least(1));
  app.add_option("--out", out_dir, "folder for every run and table1.md/json/png");
  return tools::run_tool(app, argc, argv, [&] {
    tools::apply_training_flags(flags, sweep.train);
    sweep.models = split_names(models);
    for (const std::string& m : sweep.models) {
      const models::ModelEntry* entry = models::find_model(m);
      if (!entry || !entry->is_grasp_model)
        throw UsageError("--models: '" + m + "' is not one of " +
                         models::join_names(models::model_names(true)));
    }
    sweep.ratios = tools::parse_number_list(ratios, "--ratios");
    for (double r : sweep.ratios)
      if (!(r > 0 && r <= 1))
        throw UsageError("--ratios: " + std::to_string(r) + " is not in (0, 1]");
    if (sweep.models.empty() || sweep.ratios.empty())
      throw UsageError("--models and --ratios need at least one value each");
    const fs::path data_path = data_dir.empty() ? data::default_dataset() : fs::path(data_dir);
    const data::GraspDataset dataset = tools::open_dataset(data_path, dataset_args);
    if (split.empty()) split = data::default_split(dataset.kind());
    const data::Split parts = tools::split_for_flag(dataset, split);
    if (split == "all")
      throw UsageError("--split all trains on the test images; use image, object or kfold:K:I");
    const train::SweepContext context{fs::absolute(data_path).string(), split, parts.train.size(),
                                      parts.test.size()};
    const Communicator& ranks = Communicator::world();
    const tools::NewOutputFolder guard(out_dir);
    if (ranks.is_root()) {
      std::ostringstream opening;  // one write, so that no other rank's line lands inside it
      opening << "sweep_ratios: " << sweep.models.size() << " models x " << sweep.ratios.size()
              << " ratios x " << sweep.seeds << " seeds on " << parts.train.size()
              << " training and " << parts.test.size() << " test images into " << out_dir << " ("
              << ranks.size() << " ranks)\n";
      std::cerr << opening.str();
    }
    const train::SweepResult result = train::run_sweep(
        dataset, parts, sweep, out_dir,
        [&](const train::SweepResult& so_far) {
          train::write_sweep_report(out_dir, so_far, sweep, context);
        },
        ranks);
    if (!ranks.is_root()) return 0;  // the root reports every rank's cells
    std::cout << "table: " << (fs::path(out_dir) / "table1.md").string()
              << "\nplot: " << (fs::path(out_dir) / "table1.png").string() << "\n";
    for (const train::SweepSummary& s : train::summarise_sweep(result))
      std::cout << s.model << " ratio " << s.ratio << ": " << s.mean << " %\n";
    return 0;
  });
}
