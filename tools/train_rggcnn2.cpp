// train_rggcnn2: trains RGGCNN2 (or RGGCNN, GGCNN, GGCNN2) on a Cornell-format folder, the
// built-in synthetic set by default: phase 1 pretrains the VQ-VAE on every training image, phase 2
// trains decoder + grasp network on the labelled share of them (--labelled-ratio). Writes the
// checkpoint (with the split and held-out ids, for evaluate_iou), the loss history as JSON and a
// loss-curve PNG into --out: last.safetensors (every epoch) and best.safetensors (the phase-2
// epoch with the best validation accuracy). `--describe NAME` prints a model's summary instead.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tool_app.hpp"
#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/summary.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/version.hpp"
#include "vqgrasp/train/report.hpp"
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train RGGCNN2 and its baselines on Cornell-format data", "train_rggcnn2"};
  std::string describe_name, model_options = "{}", data_dir, out_dir = "runs/rggcnn2",
                             split = "image", input = "rgb";
  bool json = false, augment = false;
  train::TrainOptions options;
  app.add_option(
      "--describe", describe_name,
      "print the summary of a model (" + models::join_names(models::model_names()) + ") and exit");
  app.add_option("--options", model_options, "model options as a JSON object");
  app.add_option("--model", options.model, "the model to train")
      ->check(CLI::IsMember(models::model_names(true)));
  app.add_option("--data", data_dir, "Cornell-format folder (default: the built-in synthetic set)");
  app.add_option("--split", split, "all, image, object or kfold:K:I (training part is used)");
  app.add_option("--labelled-ratio", options.labelled_ratio,
                 "share of the training images whose labels phase 2 uses, in (0, 1]")
      ->check(CLI::Range(1e-9, 1.0));
  app.add_option("--pretrain-epochs", options.pretrain_epochs, "phase 1 epochs (cascades only)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--epochs", options.grasp_epochs, "phase 2 epochs")->check(CLI::PositiveNumber);
  app.add_option("--batch", options.batch_size, "batch size")->check(CLI::PositiveNumber);
  app.add_option("--batches-per-epoch", options.grasp_batches_per_epoch,
                 "phase 2 batches per epoch, each from fresh shuffles and augmentation "
                 "(default: one pass over the labelled images)");
  app.add_option("--lr", options.grasp_learning_rate, "phase 2 learning rate (Adam)");
  app.add_option("--pretrain-lr", options.pretrain_learning_rate, "phase 1 learning rate (Adam)");
  app.add_option("--crop", options.sample.crop.crop_size, "side of the crop about the grasps")
      ->check(CLI::Range(32, 4096));
  app.add_option("--size", options.sample.crop.output_size,
                 "network input side (default: the crop side)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--input", input, "rgb (the paper's), depth or rgbd")
      ->check(CLI::IsMember({"rgb", "depth", "rgbd"}));
  app.add_flag("--augment", augment, "random 90-degree rotations and zoom in [0.5, 1]");
  app.add_option("--workers", options.workers, "loader threads")->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "seed of the partition, initialisation and order");
  app.add_option("--val-share", options.validation_share,
                 "share of the training images held back and scored after every phase-2 epoch "
                 "(best.safetensors keeps the best); 0: none")
      ->check(CLI::Range(0.0, 0.9));
  app.add_option("--out", out_dir, "folder for the checkpoint, history and pictures");
  app.add_flag("--json", json, "print one JSON object (or the summary with --describe)");
  return tools::run_tool(app, argc, argv, [&] {
    if (!describe_name.empty()) return describe(describe_name, model_options, json);
    options.model_options = model_options;
    options.sample.input = data::parse_input_kind(input);
    options.sample.crop.random_rotate = options.sample.crop.random_zoom = augment;
    const fs::path data_path = data_dir.empty() ? data::default_dataset() : fs::path(data_dir);
    const data::CornellDataset dataset(data_path);
    if (dataset.size() == 0) throw FileError(data_path.string(), "no Cornell samples found");
    data::Split parts;
    try {
      parts = data::make_split(dataset, split);
    } catch (const ValueError& e) {
      throw UsageError(e.what());
    }
    fs::create_directories(out_dir);
    std::cerr << "train_rggcnn2: " << options.model << " on " << parts.train.size()
              << " training images (" << dataset.incomplete().size()
              << " incomplete samples skipped), labelled ratio " << options.labelled_ratio << "\n";

    models::CheckpointInfo info;
    info.labelled_ratio = options.labelled_ratio;
    info.split = Json{{"spec", split}, {"data", fs::absolute(data_path).string()}}.dump();
    const data::CropOptions& crop = options.sample.crop;
    info.extra["crop_size"] = std::to_string(crop.crop_size);
    info.extra["input_size"] =
        std::to_string(crop.output_size > 0 ? crop.output_size : crop.crop_size);
    for (std::size_t i : parts.test) info.held_out.push_back("pcd" + dataset[i].id);
    // last.safetensors after every epoch; best.safetensors after each phase-2 epoch whose
    // validation accuracy is the highest so far (ties to the later epoch), or every phase-2
    // epoch without validation.
    const fs::path checkpoint = fs::path(out_dir) / "last.safetensors";
    const fs::path best = fs::path(out_dir) / "best.safetensors";
    double best_accuracy = -1.0;
    const train::TrainingRun run = train::train_two_phase(
        dataset, parts.train, options, [&](const train::EpochRecord& record, models::Model& m) {
          info.phase = record.phase;
          info.epoch = record.epoch;
          models::save_checkpoint(checkpoint, m, info);
          if (record.phase != "grasp") return;
          const double accuracy = record.metric("val_accuracy").value_or(0.0);
          if (accuracy < best_accuracy) return;
          best_accuracy = accuracy;
          info.extra["val_accuracy"] = std::to_string(accuracy);
          models::save_checkpoint(best, m, info);
          info.extra.erase("val_accuracy");
        });
    info.extra["labelled_images"] = std::to_string(run.partition.labelled.size());
    info.extra["unlabelled_images"] = std::to_string(run.partition.unlabelled.size());
    models::save_checkpoint(checkpoint, *run.model, info);
    if (!run.validation.empty())
      std::cerr << "train_rggcnn2: best validation accuracy " << 100 * best_accuracy << "% over "
                << run.validation.size() << " images, kept in " << best.string() << "\n";

    tools::write_text_file(fs::path(out_dir) / "history.json",
                           train::history_json(run.history, 2) + "\n");
    train::save_loss_chart(fs::path(out_dir) / "loss.png", run.history, options.model,
                           options.labelled_ratio);
    if (json)
      std::cout << train::run_summary_json(run, options, checkpoint, parts.test.size()) << "\n";
    else
      std::cout << "checkpoint: " << checkpoint.string()
                << "\nloss curve: " << (fs::path(out_dir) / "loss.png").string() << "\n";
    return 0;
  });
}
