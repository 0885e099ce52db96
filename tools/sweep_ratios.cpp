// sweep_ratios: the paper's Table 1 as one command. Models x labelled ratios x seeds on one split
// of one Cornell-format folder (the built-in synthetic set by default), or on every fold of a
// k-fold cross-validation (--folds K, contiguous or, with --fold-seed, shuffled folds); phase 1
// once per seed and fold, reused by every cascade at every ratio; every cell scored on its fold's
// test images (and on an out-of-domain folder) from its best-on-validation and last checkpoints
// and its snapshots (--snapshot-epochs: the budget curve); the labelled images a random choice
// or, with --label-next-from, those another sweep's networks are least sure of. Writes
// table1.md, table1.json and table1.png into --out, after every cell; run it
// again with the same --out to resume an interrupted sweep. Under `mpirun -np N` (a build with
// VQG_WITH_MPI) the runs are spread over the ranks and rank 0 writes the table.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "dataset_cli.hpp"
#include "tool_app.hpp"
#include "training_flags.hpp"
#include "vqgrasp/data/splits.hpp"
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
  int folds = 0;
  app.add_option("--folds", folds,
                 "cross-validation: K folds (of contiguous images unless --fold-seed), each tested "
                 "once per cell "
                 "(instead of --split)")
      ->check(tools::at_least(2));
  std::uint64_t fold_seed = 0;
  CLI::Option* fold_seed_flag = app.add_option(
      "--fold-seed", fold_seed,
      "with --folds: folds of the images shuffled with this seed (image-wise, the paper's "
      "protocol) instead of contiguous blocks");
  std::string snapshots, out_of_domain_dir;
  app.add_option("--snapshot-epochs", snapshots,
                 "comma-separated phase-2 epochs after which each cell keeps and scores a snapshot "
                 "of its weights (the budget curve, budget.md/png; needs a constant learning rate "
                 "and --patience 0)");
  app.add_option("--score-checkpoint", sweep.score_checkpoint,
                 "the checkpoint that gives a cell's figures: best (on validation), last, or "
                 "epochE (a snapshot)");
  app.add_option("--out-of-domain", out_of_domain_dir,
                 "also score every checkpoint on all images of this Cornell or Jacquard folder "
                 "(table1_out_of_domain.md/json/png)");
  std::string label_next_from;
  double label_next_ratio = 0;
  CLI::Option* label_next_ratio_flag = nullptr;
  app.add_option("--label-next-from", label_next_from,
                 "label by uncertainty: each cell labels the images of the cell at "
                 "--label-next-ratio in this sweep folder (same model, seed, fold and options), "
                 "then those its last checkpoint is least sure of, instead of a random choice");
  label_next_ratio_flag =
      app.add_option("--label-next-ratio", label_next_ratio,
                     "with --label-next-from: the ratio of the cells whose networks choose");
  app.add_option("--models", models,
                 "comma-separated models, each optionally with its own ratios "
                 "(ggcnn:1 or rggcnn:0.3:1 instead of --ratios)");
  app.add_option("--ratios", ratios, "comma-separated labelled ratios in (0, 1]");
  app.add_option("--seeds", sweep.seeds, "seeds 1..N per cell (mean ± sd when N > 1)")
      ->check(tools::at_least(1));
  app.add_option("--out", out_dir, "folder for every run and table1.md/json/png");
  app.add_flag("--finished-only", sweep.finished_only,
               "train nothing: write table1.md/json/png from the cells already finished in --out "
               "(the report of a study still under way; one process)");
  return tools::run_tool(app, argc, argv, [&] {
    tools::apply_training_flags(flags, sweep.train);
    sweep.models.clear();
    for (const std::string& item : split_names(models)) {
      const std::size_t colon = item.find(':');
      const std::string m = item.substr(0, colon);
      const models::ModelEntry* entry = models::find_model(m);
      if (!entry || !entry->is_grasp_model)
        throw UsageError("--models: '" + m + "' is not one of " +
                         models::join_names(models::model_names(true)));
      if (std::find(sweep.models.begin(), sweep.models.end(), m) != sweep.models.end())
        throw UsageError("--models: '" + m + "' is named twice");
      sweep.models.push_back(m);
      if (colon != std::string::npos) {
        std::string own = item.substr(colon + 1);
        std::replace(own.begin(), own.end(), ':', ',');
        sweep.model_ratios[m] = tools::parse_number_list(own, "--models " + m);
      }
    }
    sweep.ratios = tools::parse_number_list(ratios, "--ratios");
    for (const std::string& m : sweep.models) {
      if (sweep.ratios_of(m).empty()) throw UsageError("--models " + m + ": at least one ratio");
      for (double r : sweep.ratios_of(m))
        if (!(r > 0 && r <= 1))
          throw UsageError("--ratios: " + std::to_string(r) + " is not in (0, 1]");
    }
    if (sweep.models.empty() || sweep.ratios.empty())
      throw UsageError("--models and --ratios need at least one value each");
    if (folds > 0 && !split.empty()) throw UsageError("--folds and --split exclude each other");
    if (*fold_seed_flag && folds == 0) throw UsageError("--fold-seed needs --folds");
    if (label_next_from.empty() != !*label_next_ratio_flag)
      throw UsageError("--label-next-from and --label-next-ratio go together");
    if (!label_next_from.empty()) {
      if (!(label_next_ratio > 0 && label_next_ratio < 1))
        throw UsageError("--label-next-ratio: " + std::to_string(label_next_ratio) +
                         " is not in (0, 1)");
      sweep.label_next = train::SweepOptions::LabelNext{label_next_from, label_next_ratio};
    }
    for (const double epoch : tools::parse_number_list(snapshots, "--snapshot-epochs")) {
      if (epoch != std::floor(epoch) || epoch < 1 || epoch > 1e9)
        throw UsageError("--snapshot-epochs: " + std::to_string(epoch) +
                         " is not a positive whole number of epochs");
      sweep.snapshot_epochs.push_back(static_cast<int>(epoch));
    }
    const fs::path data_path = data_dir.empty() ? data::default_dataset() : fs::path(data_dir);
    const data::GraspDataset dataset = tools::open_dataset(data_path, dataset_args);
    std::vector<data::Split> parts;
    if (folds > 0) {
      if (static_cast<std::size_t>(folds) > dataset.size())
        throw UsageError("--folds: " + std::to_string(folds) + " folds of " +
                         std::to_string(dataset.size()) + " images");
      const std::optional<std::uint64_t> shuffle =
          *fold_seed_flag ? std::optional<std::uint64_t>(fold_seed) : std::nullopt;
      parts = data::k_fold(dataset.size(), folds, shuffle);
      split = "kfold:" + std::to_string(folds) + (shuffle ? ":" + std::to_string(fold_seed) : "");
    } else {
      if (split.empty()) split = data::default_split(dataset.kind());
      if (split == "all")
        throw UsageError("--split all trains on the test images; use image, object or kfold:K:I");
      parts = {tools::split_for_flag(dataset, split)};
    }
    std::size_t test_images = 0;
    for (const data::Split& p : parts) test_images += p.test.size();
    const train::SweepContext context{
        fs::absolute(data_path).lexically_normal().string(),
        split,
        parts.front().train.size(),
        test_images,
        static_cast<int>(parts.size()),
        *fold_seed_flag ? std::optional<std::uint64_t>(fold_seed) : std::nullopt};
    std::optional<data::GraspDataset> out_of_domain;
    if (!out_of_domain_dir.empty())
      out_of_domain.emplace(tools::open_dataset(out_of_domain_dir, tools::DatasetArgs{}));
    const Communicator& ranks = Communicator::world();
    const tools::NewOutputFolder guard(out_dir);
    if (ranks.is_root()) {
      std::ostringstream opening;  // one write, so that no other rank's line lands inside it
      std::size_t cells = 0;
      for (const std::string& m : sweep.models) cells += sweep.ratios_of(m).size();
      opening << "sweep_ratios: ";
      if (sweep.model_ratios.empty())
        opening << sweep.models.size() << " models x " << sweep.ratios.size() << " ratios";
      else
        opening << cells << " model-ratio cells of " << sweep.models.size() << " models";
      opening << " x " << sweep.seeds << " seeds";
      if (folds > 0) opening << " x " << folds << " folds";
      opening << " on " << context.train_images << " training and " << test_images << " test images"
              << (folds > 0 ? " per fold and in all" : "") << " into " << out_dir << " ("
              << ranks.size() << " ranks)\n";
      std::cerr << opening.str();
    }
    const train::SweepResult result = train::run_sweep(
        dataset, parts, sweep, out_dir,
        [&](const train::SweepResult& so_far) {
          train::write_sweep_report(out_dir, so_far, sweep, context);
        },
        ranks, out_of_domain ? &*out_of_domain : nullptr);
    if (!ranks.is_root()) return 0;  // the root reports every rank's cells
    std::cout << "table: " << (fs::path(out_dir) / "table1.md").string()
              << "\nplot: " << (fs::path(out_dir) / "table1.png").string() << "\n";
    for (const train::SweepSummary& s : train::summarise_sweep(result, context.folds))
      std::cout << s.model << " ratio " << s.ratio << ": " << s.mean << " %\n";
    for (const train::PairedComparison& p : train::paired_comparisons(result))
      std::cout << p.cascade << " against " << p.baseline << " at ratio " << p.ratio << " seed "
                << p.seed << ": " << p.only_cascade << " images only the cascade gets right, "
                << p.only_baseline << " only the baseline, McNemar p " << p.p_value << "\n";
    return 0;
  });
}
