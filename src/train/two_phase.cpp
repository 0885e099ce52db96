// Phase 1 and phase 2 training loops over the batch loader, with Adam.
#include "vqgrasp/train/two_phase.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/data/loader.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/models/cascade.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/progress.hpp"
#include "vqgrasp/train/losses.hpp"

namespace vqgrasp::train {
namespace {
using Clock = std::chrono::steady_clock;

nn::NamedTensors trainable(const nn::Module& module) {
  nn::NamedTensors out;
  for (const auto& [name, p] : module.named_parameters())
    if (p.requires_grad()) out.emplace_back(name, p);
  return out;
}

data::LoaderOptions loader_options(const TrainOptions& options, std::uint64_t seed) {
  data::LoaderOptions l;
  l.batch_size = options.batch_size;
  l.seed = seed;
  l.workers = options.workers;
  l.sample = options.sample;
  return l;
}

std::string format_metric(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

// One training step's result: the batch loss and its named metrics.
struct StepResult {
  double loss = 0.0;
  Metrics metrics;
};

// Metrics added to an epoch's record after its last batch (validation), or none.
using EpochMetrics = std::function<Metrics()>;

// Runs `epochs` epochs of `step` over `loader`; each epoch's record holds the means, then what
// `after_epoch` adds.
void run_phase(const std::string& phase, int epochs, data::BatchLoader& loader,
               models::Model& model, const std::function<StepResult(const data::Batch&)>& step,
               const EpochMetrics& after_epoch, TrainingRun& run, const EpochCallback& on_epoch) {
  for (int epoch = 1; epoch <= epochs; ++epoch) {
    const auto start = Clock::now();
    loader.start_epoch(epoch);
    ProgressLine progress(phase + " epoch " + std::to_string(epoch) + "/" + std::to_string(epochs),
                          static_cast<std::int64_t>(loader.batches_per_epoch()));
    double total = 0.0;
    Metrics sums;
    std::size_t images = 0, batches = 0;
    while (auto batch = loader.next()) {
      const StepResult result = step(*batch);
      if (!std::isfinite(result.loss))
        throw Error(phase + " epoch " + std::to_string(epoch) + " batch " +
                    std::to_string(batches + 1) + ": the loss is " + std::to_string(result.loss) +
                    "; training stopped (the checkpoints of the last finished epoch are kept)");
      total += result.loss;
      if (sums.empty()) sums.assign(result.metrics.size(), {"", 0.0});
      for (std::size_t i = 0; i < result.metrics.size(); ++i) {
        sums[i].first = result.metrics[i].first;
        sums[i].second += result.metrics[i].second;
      }
      images += batch->indices.size();
      char extra[48];
      std::snprintf(extra, sizeof extra, "loss %.4f", total / static_cast<double>(++batches));
      progress.update(static_cast<std::int64_t>(batches), extra);
    }
    const double count = static_cast<double>(std::max<std::size_t>(batches, 1));
    std::string summary = "loss " + format_metric(total / count);
    for (auto& entry : sums) entry.second /= count;
    if (after_epoch)
      for (auto& entry : after_epoch()) sums.push_back(std::move(entry));
    for (const auto& entry : sums) summary += " " + entry.first + " " + format_metric(entry.second);
    progress.finish(summary);
    EpochRecord record{phase,
                       epoch,
                       total / count,
                       images,
                       std::chrono::duration<double>(Clock::now() - start).count(),
                       std::move(sums)};
    run.history.push_back(record);
    if (on_epoch) on_epoch(record, model);
  }
}
// The model options with every network's input channels set to those of `input` (rgb 3,
// depth 1, rgbd 4); an explicit different count is the caller's error.
std::string with_input_channels(const models::ModelEntry& entry, const std::string& options_json,
                                data::InputKind input) {
  nlohmann::json options =
      nlohmann::json::parse(options_json.empty() ? "{}" : options_json, nullptr, false);
  if (!options.is_object())  // the factory reports what is wrong with it
    return options_json;
  const int channels = data::input_channels(input);
  const auto set = [&](nlohmann::json& o, const std::string& where) {
    if (!o.is_object()) return;
    const auto given = o.find("input_channels");
    if (given != o.end() && !(given->is_number_integer() && *given == channels))
      throw ValueError("train: " + where + "input_channels is " + given->dump() + " but --input " +
                       data::to_string(input) + " gives " + std::to_string(channels) + " channels");
    o["input_channels"] = channels;
  };
  if (entry.has_pretraining) {
    const std::string grasp = entry.name.substr(1);  // rggcnn2 -> ggcnn2
    for (const std::string& part : {std::string("vqvae"), grasp}) {
      if (!options.contains(part)) options[part] = nlohmann::json::object();
      set(options[part], part + ".");
    }
  } else {
    set(options, "");
  }
  return options.dump();
}

// Scores `images` with the detector evaluate_iou uses (the training crop and size, top-1,
// exact IoU), then puts the model back in training mode.
detect::Evaluation validate(const data::CornellDataset& dataset,
                            const std::vector<std::size_t>& images,
                            const std::shared_ptr<models::Model>& model,
                            const TrainOptions& options) {
  detect::DetectorOptions d;
  d.crop_size = options.sample.crop.crop_size;
  d.input_size = options.sample.crop.output_size;
  const detect::GraspDetector detector(std::dynamic_pointer_cast<models::GraspModel>(model), d);
  const detect::Evaluation e = detect::evaluate(dataset, images, [&](const data::Sample& s) {
    return std::optional<detect::ImagePrediction>(detect::detect_sample(detector, s));
  });
  model->train();
  return e;
}
}  // namespace

TrainingRun train_two_phase(const data::CornellDataset& dataset,
                            const std::vector<std::size_t>& train, const TrainOptions& options,
                            const EpochCallback& on_epoch) {
  const models::ModelEntry* entry = models::find_model(options.model);
  if (!entry || !entry->is_grasp_model)
    throw ValueError("train: model '" + options.model + "' is not a grasp model (" +
                     models::join_names(models::model_names(true)) + ")");
  if (options.validation_share < 0 || options.validation_share >= 1)
    throw ValueError("train: the validation share must be in [0, 1), not " +
                     std::to_string(options.validation_share));
  TrainingRun run;
  const auto held = static_cast<std::size_t>(
      std::lround(options.validation_share * static_cast<double>(train.size())));
  auto [validation, rest] = data::seeded_split(train, held, options.seed + 4);
  run.validation = std::move(validation);
  if (rest.empty()) throw ValueError("train: no training images left after validation");
  run.partition = data::partition_labelled(rest, options.labelled_ratio, options.seed);
  run.model = models::make_model(
      options.model, with_input_channels(*entry, options.model_options, options.sample.input),
      options.seed);
  run.model->train();
  Generator gen(options.seed + 1);

  if (entry->has_pretraining) {
    auto& cascade = dynamic_cast<models::Cascade&>(*run.model);
    // Phase 1: every training image, its labels unused.
    data::BatchLoader images(dataset, rest, false, loader_options(options, options.seed + 2));
    optim::Adam adam(trainable(cascade.vqvae()), {options.pretrain_learning_rate});
    run_phase(
        "pretrain", options.pretrain_epochs, images, *run.model,
        [&](const data::Batch& batch) {
          adam.zero_grad();
          const models::VQVAEOutput output = cascade.vqvae().forward(batch.input);
          const VQVAELoss loss =
              vqvae_loss(output, batch.input,
                         options.normalise_reconstruction ? inverse_variance(batch.input) : 1.0f);
          loss.total.backward();
          adam.step();
          return StepResult{loss.total.item(),
                            {{"reconstruction", loss.reconstruction},
                             {"quantizer", loss.quantizer},
                             {"perplexity", output.vq.perplexity},
                             {"codes_used", output.vq.codes_used},
                             {"restarted", static_cast<double>(output.vq.restarted)}}};
        },
        {}, run, on_epoch);
    cascade.freeze_representation();
    cascade.reinitialise_decoder(gen);
  }

  // Phase 2: the labelled images only.
  auto& model = dynamic_cast<models::GraspModel&>(*run.model);
  data::LoaderOptions grasp_loader = loader_options(options, options.seed + 3);
  grasp_loader.batches_per_epoch = options.grasp_batches_per_epoch;
  data::BatchLoader labelled(dataset, run.partition.labelled, true, grasp_loader);
  optim::Adam adam(trainable(model), {options.grasp_learning_rate});
  run_phase(
      "grasp", options.grasp_epochs, labelled, *run.model,
      [&](const data::Batch& batch) {
        adam.zero_grad();
        const GraspLoss loss = grasp_loss(model.forward(batch.input), batch.targets);
        loss.total.backward();
        adam.step();
        return StepResult{loss.total.item(),
                          {{"quality", loss.quality},
                           {"cos2", loss.cos2},
                           {"sin2", loss.sin2},
                           {"width", loss.width}}};
      },
      [&]() -> Metrics {
        if (run.validation.empty()) return {};
        const detect::Evaluation e = validate(dataset, run.validation, run.model, options);
        return {{"val_accuracy", e.summary.accuracy},
                {"val_ci_low", e.summary.ci95.low},
                {"val_ci_high", e.summary.ci95.high}};
      },
      run, on_epoch);
  return run;
}

}  // namespace vqgrasp::train
