// train_rggcnn2: trains RGGCNN2 (or RGGCNN, GGCNN, GGCNN2, GR-ConvNet3) on a Cornell-format
// folder, the built-in synthetic set by default: phase 1 pretrains the VQ-VAE on every training
// image, phase 2 trains decoder + grasp network on the labelled share of them (--labelled-ratio).
// Writes the run folder of train/run_folder.hpp into --out after every epoch (last and best
// checkpoints with the split, held-out ids and preprocessing, for evaluate_iou; history.json;
// loss.png); --resume continues an interrupted run, --phase pretrain / --pretrained split the
// phases between runs, --init fine-tunes a GGCNN, GGCNN2 or GR-ConvNet3 from a checkpoint (an
// imported one, say).
// `--describe NAME` prints a model's summary instead. Under `mpirun -np N` (a build with
// VQG_WITH_MPI) the ranks train data-parallel: each its shard of every batch, rank 0 writes.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dataset_cli.hpp"
#include "tool_app.hpp"
#include "training_flags.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/summary.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/version.hpp"
#include "vqgrasp/train/report.hpp"
#include "vqgrasp/train/run_folder.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace {
using namespace vqgrasp;
namespace fs = std::filesystem;
using Json = nlohmann::json;

int describe(const std::string& name, const std::string& options, bool json) {
  std::shared_ptr<models::Model> model;
  try {
    model = models::make_model(name, options);
  } catch (const ValueError& e) {
    throw UsageError(e.what());  // a bad model name or option is the caller's
  }
  const auto summary = models::summarize(*model);
  std::cout << (json ? models::summary_json(summary) + "\n" : models::format_summary(summary));
  return 0;
}

// The dataset and training images a run's checkpoint names (its split's "data" and "spec").
struct RunData {
  fs::path path;
  std::string spec;  ///< "" until the dataset's kind gives its default split
  tools::DatasetArgs dataset;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train RGGCNN2 and its baselines on Cornell or Jacquard data", "train_rggcnn2"};
  std::string describe_name, data_dir, out_dir = "runs/rggcnn2", split, phase = "both", resume_dir,
                                       pretrained, init;
  bool json = false;
  train::TrainOptions options;
  tools::TrainingFlags flags;
  tools::DatasetArgs dataset_args;
  train::RunOutput output;
  app.add_option(
      "--describe", describe_name,
      "print the summary of a model (" + models::join_names(models::model_names()) + ") and exit");
  // The options that define a run (a resumed run keeps its own).
  std::vector<CLI::Option*> defining = tools::add_training_flags(app, options, flags);
  for (CLI::Option* o : std::vector<CLI::Option*>{
           app.add_option("--model", options.model, "the model to train")
               ->check(CLI::IsMember(models::model_names(true))),
           app.add_option("--data", data_dir,
                          "Cornell or Jacquard folder (default: the built-in synthetic set)"),
           app.add_option("--split", split,
                          "all, image, object or kfold:K:I[:S] (training part is used; default: "
                          "image for Cornell, object for Jacquard)"),
           app.add_option("--labelled-ratio", options.labelled_ratio,
                          "share of the training images whose labels phase 2 uses, in (0, 1]")
               ->check(CLI::Range(1e-9, 1.0)),
           app.add_option("--phase", phase,
                          "both, or pretrain: phase 1 alone (cascades; its VQ-VAE is written to "
                          "vqvae.safetensors for --pretrained)")
               ->check(CLI::IsMember({"both", "pretrain"})),
           app.add_option("--pretrained", pretrained,
                          "start phase 2 from this phase-1 VQ-VAE (vqvae.safetensors of a "
                          "--phase pretrain run, or a cascade's checkpoint) instead of phase 1"),
           app.add_option("--init", init,
                          "GGCNN, GGCNN2: fine-tune from this checkpoint's weights (trained, or "
                          "imported by import_checkpoint; its model options unless --options "
                          "gives others; --input must match its input)")
               ->check(CLI::ExistingFile),
           app.add_option("--seed", options.seed,
                          "seed of the partition, initialisation and order"),
           app.add_option("--out", out_dir, "folder for the checkpoints, history and pictures")})
    defining.push_back(o);
  for (CLI::Option* o : tools::add_dataset_options(app, dataset_args)) defining.push_back(o);
  app.add_option("--resume", resume_dir,
                 "continue the interrupted run in this folder from its last.safetensors, with "
                 "the options it was started with");
  app.add_option("--stop-after", output.stop_after_epochs,
                 "stop after this many epochs in all (both phases), as if killed; --resume "
                 "continues")
      ->check(tools::at_least(0));
  app.add_flag("--json", json, "print one JSON object (or the summary with --describe)");
  return tools::run_tool(app, argc, argv, [&] {
    if (!describe_name.empty()) return describe(describe_name, flags.model_options, json);
    train::TrainingRun run;
    RunData source;
    if (!resume_dir.empty()) {
      for (const CLI::Option* o : defining)
        if (o->count() > 0)
          throw UsageError(o->get_name() +
                           " cannot be given with --resume: a resumed run keeps "
                           "the options it was started with");
      const train::RunRecord record = train::read_run(resume_dir);
      options = record.options;
      const train::RunData recorded = train::run_data_from_json(
          record.info.split, (fs::path(resume_dir) / train::kLastCheckpoint).string());
      source = {recorded.data, recorded.spec, {recorded.dataset, recorded.jacquard_depth}};
      out_dir = resume_dir;
    } else {
      tools::apply_training_flags(flags, options);
      options.pretrain_only = phase == "pretrain";
      options.pretrained = pretrained;
      options.init = init;
      if (!init.empty()) {
        const models::CheckpointInfo info = models::read_checkpoint_info(init);
        if (info.model != options.model)
          throw UsageError("--init: " + init + " holds a '" + info.model + "' model, not the '" +
                           options.model + "' of --model");
        if (Json::parse(options.model_options, nullptr, false) == Json::object())
          options.model_options = info.options;
      }
      source = {data_dir.empty() ? data::default_dataset() : fs::path(data_dir), split,
                dataset_args};
    }
    const data::GraspDataset dataset = tools::open_dataset(source.path, source.dataset);
    if (source.spec.empty()) source.spec = data::default_split(dataset.kind());
    const data::Split parts = tools::split_for_flag(dataset, source.spec);
    const Communicator& ranks = Communicator::world();
    if (ranks.is_root())
      std::cerr << "train_rggcnn2: " << options.model << " on " << parts.train.size()
                << " training images (" << dataset.incomplete().size()
                << " incomplete samples skipped"
                << (dataset.unlabelled().empty() ? ""
                                                 : ", but a phase 1 reads the " +
                                                       std::to_string(dataset.unlabelled().size()) +
                                                       " that are images without labels")
                << "), labelled ratio " << options.labelled_ratio
                << (options.precision == ConvPrecision::bf16 ? ", convolutions in bf16" : "")
                << (resume_dir.empty() ? "" : ", resumed from " + resume_dir)
                << (ranks.size() > 1
                        ? ", data-parallel over " + std::to_string(ranks.size()) + " ranks"
                        : "")
                << "\n";
    const tools::NewOutputFolder guard(out_dir);
    output.dir = out_dir;
    output.info.split = train::run_data_json(
        {source.path, source.spec, data::to_string(dataset.kind()), source.dataset.depth});
    for (std::size_t i : parts.test) output.info.held_out.push_back(dataset[i].name);
    try {
      run = resume_dir.empty()
                ? train::train_two_phase(dataset, parts.train, options, output, {}, ranks)
                : train::resume_two_phase(dataset, parts.train, output, {}, ranks);
    } catch (const ValueError& e) {
      throw UsageError(e.what());  // options that do not fit the model or the data
    }
    if (!ranks.is_root()) return 0;  // the root reports for all
    const fs::path checkpoint = fs::path(out_dir) / train::kLastCheckpoint;
    if (!run.finished)
      std::cerr << "train_rggcnn2: stopped after " << run.history.size()
                << " epochs; continue with --resume " << out_dir << "\n";
    else if (run.best_val_accuracy >= 0)
      std::cerr << "train_rggcnn2: best validation accuracy " << 100 * run.best_val_accuracy
                << "% over " << run.validation.size() << " images, kept in "
                << (fs::path(out_dir) / train::kBestCheckpoint).string() << "\n";
    if (json)
      std::cout << train::run_summary_json(run, options, dataset, checkpoint, parts.test.size())
                << "\n";
    else
      std::cout << "checkpoint: " << checkpoint.string()
                << "\nloss curve: " << (fs::path(out_dir) / train::kLossChart).string() << "\n";
    return 0;
  });
}
