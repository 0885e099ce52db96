// Phase 1 and phase 2 training loops over the batch loader, with Adam; data-parallel over the
// ranks of a communicator (each a shard of every batch, one gradient sum per step).
#include "vqgrasp/train/two_phase.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/data/loader.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/detect/width_calibration.hpp"
#include "vqgrasp/models/cascade.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/nn/state_dict.hpp"
#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/progress.hpp"
#include "vqgrasp/train/gradient_sum.hpp"
#include "vqgrasp/train/losses.hpp"
#include "vqgrasp/train/report.hpp"
#include "vqgrasp/train/run_folder.hpp"

namespace vqgrasp::train {
namespace {
using Clock = std::chrono::steady_clock;

nn::NamedTensors trainable(const nn::Module& module) {
  nn::NamedTensors out;
  for (const auto& [name, p] : module.named_parameters())
    if (p.requires_grad()) out.emplace_back(name, p);
  return out;
}

// This rank's shard of every batch of `seed`'s order.
data::LoaderOptions loader_options(const TrainOptions& options, std::uint64_t seed,
                                   const Communicator& ranks) {
  data::LoaderOptions l;
  l.shard_index = ranks.rank();
  l.shard_count = ranks.size();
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
  double allreduce_seconds = 0.0;
};

// The end of a step on this rank's shard of the batch: backpropagates `loss` weighted by the
// shard's share of the batch, sums the gradients and the (equally weighted) loss and `parts` over
// the ranks, and steps `optimizer` with the whole batch's gradient.
StepResult finish_step(const Tensor& loss, const Metrics& parts, const data::Batch& batch,
                       optim::Optimizer& optimizer, const Communicator& ranks) {
  const float share =
      static_cast<float>(batch.indices.size()) / static_cast<float>(batch.whole_size);
  mul(loss, share).backward();
  std::vector<float> figures{loss.item() * share};
  for (const auto& part : parts) figures.push_back(static_cast<float>(part.second) * share);
  StepResult result;
  result.allreduce_seconds = sum_gradients(optimizer.parameters(), figures, ranks);
  optimizer.step();
  result.loss = figures[0];
  for (std::size_t i = 0; i < parts.size(); ++i)
    result.metrics.emplace_back(parts[i].first, figures[i + 1]);
  return result;
}

// Metrics added to an epoch's record after its last batch (validation), or none.
using EpochMetrics = std::function<Metrics()>;

// What a phase needs besides its step: its optimiser (whose learning rate follows the schedule),
// the files to write after each epoch and when to stop.
struct PhaseContext {
  const TrainOptions& options;
  const Communicator& ranks;  // the root alone prints progress and calls on_epoch
  RunFolder* folder;          // null: no files (every rank but the root)
  int stop_after_epochs;
  const EpochCallback& on_epoch;
  // The JSON object resuming needs besides the model and optimiser state.
  std::function<std::string()> resume_state;
  // True when the phase is to stop before its next epoch (early stopping), or empty.
  std::function<bool(const std::vector<EpochRecord>&)> converged = {};
};

// Runs epochs first_epoch..epochs of `step` over `loader`; each epoch's record holds the means,
// then what `after_epoch` adds. Returns false when the run is to stop early.
bool run_phase(const std::string& phase, int first_epoch, int epochs, double learning_rate,
               data::BatchLoader& loader, models::Model& model, optim::Optimizer& optimizer,
               const std::function<StepResult(const data::Batch&)>& step,
               const EpochMetrics& after_epoch, TrainingRun& run, const PhaseContext& context) {
  for (int epoch = first_epoch; epoch <= epochs; ++epoch) {
    if (context.converged && context.converged(run.history)) {
      if (context.ranks.is_root())
        std::cerr << phase + ": stopped early before epoch " + std::to_string(epoch) + "/" +
                         std::to_string(epochs) + " (no better validation for " +
                         std::to_string(context.options.patience) + " epochs)\n";
      break;
    }
    const auto start = Clock::now();
    optimizer.set_learning_rate(learning_rate * context.options.lr_schedule.factor(epoch, epochs));
    loader.start_epoch(epoch);
    std::optional<ProgressLine> progress;
    if (context.ranks.is_root())
      progress.emplace(phase + " epoch " + std::to_string(epoch) + "/" + std::to_string(epochs),
                       static_cast<std::int64_t>(loader.batches_per_epoch()));
    double total = 0.0, allreduce_seconds = 0.0;
    Metrics sums;
    std::size_t images = 0, batches = 0;
    while (auto batch = loader.next()) {
      const StepResult result = step(*batch);
      if (!std::isfinite(result.loss))
        throw Error(phase + " epoch " + std::to_string(epoch) + " batch " +
                    std::to_string(batches + 1) + ": the loss is " + std::to_string(result.loss) +
                    "; training stopped (the checkpoints of the last finished epoch are kept)");
      total += result.loss;
      allreduce_seconds += result.allreduce_seconds;
      if (sums.empty()) sums.assign(result.metrics.size(), {"", 0.0});
      for (std::size_t i = 0; i < result.metrics.size(); ++i) {
        sums[i].first = result.metrics[i].first;
        sums[i].second += result.metrics[i].second;
      }
      images += batch->whole_size;
      char extra[48];
      std::snprintf(extra, sizeof extra, "loss %.4f", total / static_cast<double>(++batches));
      if (progress) progress->update(static_cast<std::int64_t>(batches), extra);
    }
    const double train_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const double count = static_cast<double>(std::max<std::size_t>(batches, 1));
    std::string summary = "loss " + format_metric(total / count);
    for (auto& entry : sums) entry.second /= count;
    if (after_epoch)
      for (auto& entry : after_epoch()) sums.push_back(std::move(entry));
    for (const auto& entry : sums) summary += " " + entry.first + " " + format_metric(entry.second);
    if (progress) progress->finish(summary);
    run.history.push_back({phase, epoch, total / count, images,
                           std::chrono::duration<double>(Clock::now() - start).count(),
                           std::move(sums), train_seconds, allreduce_seconds});
    if (context.folder)
      context.folder->save_epoch(model, optimizer, run.history, context.resume_state());
    if (context.on_epoch) {  // the root's answer, on every rank
      std::vector<double> go_on{1.0};
      if (context.ranks.is_root()) go_on[0] = context.on_epoch(run.history.back(), model);
      context.ranks.broadcast(go_on);
      if (go_on[0] == 0.0) return false;
    }
    if (context.stop_after_epochs > 0 &&
        run.history.size() >= static_cast<std::size_t>(context.stop_after_epochs))
      return false;
  }
  return true;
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
  if (entry.has_pretraining()) {
    for (const std::string& part : {std::string("vqvae"), entry.cascade_grasp_network}) {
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
detect::Evaluation validate(const data::GraspDataset& dataset,
                            const std::vector<std::size_t>& images,
                            const std::shared_ptr<models::Model>& model,
                            const TrainOptions& options) {
  detect::DetectorOptions d;
  d.crop_size = options.sample.crop.crop_size;
  d.input_size = options.sample.crop.output_size;
  d.post_process.width_scale = options.sample.width_scale;
  const detect::GraspDetector detector(std::dynamic_pointer_cast<models::GraspModel>(model), d);
  const detect::Evaluation e =
      detect::evaluate(dataset, images, detect::detector_predictor(detector));
  model->train();
  return e;
}
}  // namespace

double best_val_accuracy(const std::vector<EpochRecord>& history) {
  double best = -1.0;
  for (const EpochRecord& r : history)
    if (r.phase == "grasp")
      if (const std::optional<double> accuracy = r.metric("val_accuracy"))
        best = std::max(best, *accuracy);
  return best;
}

int epochs_since_best(const std::vector<EpochRecord>& history) {
  double best = -1.0;
  int since = 0;
  for (const EpochRecord& r : history)
    if (r.phase == "grasp")
      if (const std::optional<double> accuracy = r.metric("val_accuracy")) {
        since = *accuracy > best ? 0 : since + 1;
        best = std::max(best, *accuracy);
      }
  return best > 0 ? since : 0;  // nothing learnt yet (a slow start): no count
}

namespace {
using nlohmann::json;

// Where a resumed run continues: after epoch `epoch` of `phase`, from the checkpoint `path`.
struct ResumePoint {
  std::filesystem::path path;
  std::string phase;
  int epoch = 0;
  std::vector<EpochRecord> history;
  json state;  // resume_state's object
};

std::string resume_state(models::Model& model) {
  auto* cascade = dynamic_cast<models::Cascade*>(&model);
  if (!cascade) return "{}";
  const nn::VectorQuantizerRestartState q = cascade->vqvae().quantizer().restart_state();
  return json{{"quantizer",
               {{"idle_batches", q.idle_batches},
                {"generator",
                 {{"words", q.generator.words},
                  {"has_spare_normal", q.generator.has_spare_normal},
                  {"spare_normal", q.generator.spare_normal}}}}}}
      .dump();
}

void restore_state(models::Model& model, const ResumePoint& resume) {
  auto* cascade = dynamic_cast<models::Cascade*>(&model);
  if (!cascade) return;
  try {
    const json& q = resume.state.at("quantizer");
    nn::VectorQuantizerRestartState state;
    state.idle_batches = q.at("idle_batches").get<std::vector<std::int64_t>>();
    const json& g = q.at("generator");
    state.generator.words = g.at("words").get<std::array<std::uint64_t, 4>>();
    state.generator.has_spare_normal = g.at("has_spare_normal").get<bool>();
    state.generator.spare_normal = g.at("spare_normal").get<double>();
    cascade->vqvae().quantizer().set_restart_state(state);
  } catch (const json::exception& e) {
    throw FileError(resume.path.string(),
                    std::string("metadata 'resume' is not readable: ") + e.what());
  } catch (const ValueError& e) {
    throw FileError(resume.path.string(), e.what());
  }
}

// The images without labels that phase 1 reads besides the training images: the dataset's
// unlabelled ones when the model has a phase 1 and runs it, else none.
const std::vector<data::Sample>& phase_one_unlabelled(const TrainOptions& options,
                                                      const data::GraspDataset& dataset) {
  static const std::vector<data::Sample> none;
  const models::ModelEntry* entry = models::find_model(options.model);
  return entry && entry->has_pretraining() && options.pretrained.empty() ? dataset.unlabelled()
                                                                         : none;
}

// Phase 2 of `cascade` starts from the VQ-VAE in `path`: a "vqvae" checkpoint or a cascade's.
void load_pretrained(models::Cascade& cascade, const std::filesystem::path& path) {
  const models::CheckpointInfo info = models::read_checkpoint_info(path);
  try {
    if (info.model == "vqvae") {
      models::load_checkpoint(path, cascade.vqvae());
    } else if (const models::ModelEntry* entry = models::find_model(info.model);
               entry && entry->has_pretraining()) {
      const std::shared_ptr<models::Model> loaded = models::load_model(path);
      nn::load_state(cascade.vqvae(), dynamic_cast<models::Cascade&>(*loaded).vqvae().state(),
                     path.string());
    } else {
      throw ValueError("holds a '" + info.model + "' model");
    }
  } catch (const ValueError& e) {
    throw ValueError("train: " + path.string() + " is not a phase-1 VQ-VAE of the shape '" +
                     cascade.name() + "' takes (a vqvae checkpoint, or a cascade's): " + e.what());
  }
}

// The width calibration of best.safetensors and of last.safetensors, each measured on the
// validation images alone (never trained on: a converged net fits its training images' widths,
// and a factor measured there shrinks its rectangles elsewhere, docs/accuracy.md §18) and stored
// in it; none when fewer than detect::kMinCalibrationImages of them have a detection, so both
// checkpoints of a run are scored the same way.
void calibrate_widths(const data::GraspDataset& dataset, const TrainingRun& run,
                      const std::filesystem::path& dir) {
  for (const char* name : {kBestCheckpoint, kLastCheckpoint}) {
    const std::filesystem::path checkpoint = dir / name;
    if (!std::filesystem::exists(checkpoint) || run.validation.empty()) continue;
    if (const std::optional<double> calibration = detect::measure_width_calibration(
            checkpoint, dataset, run.validation, detect::kMinCalibrationImages))
      detect::write_width_calibration(checkpoint, *calibration, checkpoint);
  }
}

// The images of `ids` among `rest` (the run's training images after validation), in order.
std::vector<std::size_t> indices_of(const data::GraspDataset& dataset,
                                    const std::vector<std::size_t>& rest,
                                    const std::vector<std::string>& ids) {
  std::map<std::string, std::size_t> index;
  for (const std::size_t i : rest) index.emplace(data::image_id(dataset[i]), i);
  std::vector<std::size_t> out;
  for (const std::string& id : ids) {
    const auto it = index.find(id);
    if (it == index.end())
      throw ValueError("train: '" + id +
                       "', to be labelled first, is not one of the run's training images (" +
                       std::to_string(rest.size()) + " after validation is held back)");
    out.push_back(it->second);
  }
  return out;
}

}  // namespace

RunImages run_images(const data::GraspDataset& dataset, const std::vector<std::size_t>& train,
                     const TrainOptions& options) {
  const auto held = static_cast<std::size_t>(
      std::lround(options.validation_share * static_cast<double>(train.size())));
  RunImages images;
  std::tie(images.validation, images.training) = data::seeded_split(train, held, options.seed + 4);
  if (images.training.empty()) throw ValueError("train: no training images left after validation");
  images.partition =
      data::partition_labelled(images.training, options.labelled_ratio, options.seed,
                               indices_of(dataset, images.training, options.labelled_first));
  return images;
}

namespace {
TrainingRun run_training(const data::GraspDataset& dataset, const std::vector<std::size_t>& train,
                         const TrainOptions& options, const RunOutput& output,
                         const EpochCallback& on_epoch, const Communicator& ranks,
                         const ResumePoint* resume) {
  const models::ModelEntry* entry = models::find_model(options.model);
  if (!entry || !entry->is_grasp_model)
    throw ValueError("train: model '" + options.model + "' is not a grasp model (" +
                     models::join_names(models::model_names(true)) + ")");
  if (options.validation_share < 0 || options.validation_share >= 1)
    throw ValueError("train: the validation share must be in [0, 1), not " +
                     std::to_string(options.validation_share));
  if (!entry->has_pretraining() && (options.pretrain_only || !options.pretrained.empty()))
    throw ValueError("train: '" + options.model +
                     "' has no phase 1 to run alone or to start from a pretrained VQ-VAE");
  if (options.pretrain_only && !options.pretrained.empty())
    throw ValueError("train: phase 1 alone and a pretrained VQ-VAE exclude each other");
  if (entry->has_pretraining() && !options.init.empty())
    throw ValueError("train: '" + options.model +
                     "' starts phase 2 from a pretrained VQ-VAE (--pretrained), not from the "
                     "weights of an initial checkpoint");
  const ConvPrecisionScope precision(options.precision);
  TrainingRun run;
  const RunImages images = run_images(dataset, train, options);
  const std::vector<std::size_t>& rest = images.training;
  const std::vector<data::Sample>& unlabelled = phase_one_unlabelled(options, dataset);
  run.validation = images.validation;
  run.partition = images.partition;
  run.model = models::make_model(
      options.model, with_input_channels(*entry, options.model_options, options.sample.input),
      options.seed);
  run.model->train();
  Generator gen(options.seed + 1);
  std::optional<RunFolder> folder;
  if (!output.dir.empty() && ranks.is_root())
    folder.emplace(output, options, training_images_stamp(dataset, train, unlabelled));
  if (resume) run.history = resume->history;
  PhaseContext context{
      options, ranks, folder ? &*folder : nullptr, output.stop_after_epochs, on_epoch, [&] {
        return resume_state(*run.model);
      }};
  const bool resume_in_grasp = resume && resume->phase == "grasp";
  const auto finish = [&](bool finished) {
    run.finished = finished;
    run.best_val_accuracy = best_val_accuracy(run.history);
    return run;
  };

  if (entry->has_pretraining() && options.pretrained.empty() && !resume_in_grasp) {
    auto& cascade = dynamic_cast<models::Cascade&>(*run.model);
    // Phase 1: every training image, its labels unused, and the images without labels yet.
    std::vector<const data::Sample*> pictures;
    for (const std::size_t i : rest) pictures.push_back(&dataset[i]);
    for (const data::Sample& s : unlabelled) pictures.push_back(&s);
    if (!unlabelled.empty() && ranks.is_root())
      std::cerr << "pretrain: " << rest.size() << " training images and " << unlabelled.size()
                << " without labels\n";
    data::BatchLoader images(std::move(pictures), false,
                             loader_options(options, options.seed + 2, ranks));
    optim::Adam adam(trainable(cascade.vqvae()), {options.pretrain_learning_rate});
    int first = 1;
    if (resume) {
      models::load_checkpoint(resume->path, *run.model, &adam);
      restore_state(*run.model, *resume);
      first = resume->epoch + 1;
    }
    nn::VectorQuantizer& quantizer = cascade.vqvae().quantizer();
    quantizer.share_batches_with(ranks);  // the codebook follows the whole batch on every rank
    const bool go_on = run_phase(
        "pretrain", first, options.pretrain_epochs, options.pretrain_learning_rate, images,
        *run.model, adam,
        [&](const data::Batch& batch) {
          adam.zero_grad();
          const models::VQVAEOutput output = cascade.vqvae().forward(batch.input);
          const float weight =
              options.normalise_reconstruction ? inverse_variance(batch.input, ranks) : 1.0f;
          const VQVAELoss loss = vqvae_loss(output, batch.input, weight);
          StepResult result = finish_step(
              loss.total, {{"reconstruction", loss.reconstruction}, {"quantizer", loss.quantizer}},
              batch, adam, ranks);
          for (const auto& whole_batch :
               Metrics{{"perplexity", output.vq.perplexity},
                       {"codes_used", output.vq.codes_used},
                       {"restarted", static_cast<double>(output.vq.restarted)}})
            result.metrics.push_back(whole_batch);
          return result;
        },
        {}, run, context);
    quantizer.share_batches_with(Communicator::self());  // phase 2 freezes it
    if (!go_on) return finish(false);
    if (folder && !run.history.empty()) folder->save_pretrained(cascade.vqvae(), run.history);
  }
  if (options.pretrain_only) return finish(true);
  if (entry->has_pretraining()) {
    auto& cascade = dynamic_cast<models::Cascade&>(*run.model);
    if (!options.pretrained.empty() && !resume_in_grasp)
      load_pretrained(cascade, options.pretrained);
    cascade.freeze_representation();
    if (!resume_in_grasp) cascade.reinitialise_decoder(gen);
  }

  // Phase 2: the labelled images only.
  auto& model = dynamic_cast<models::GraspModel&>(*run.model);
  if (!options.init.empty() && !resume_in_grasp) {
    try {
      models::load_checkpoint(options.init, model);
    } catch (const ValueError& e) {
      throw FileError(options.init.string(), std::string("cannot start from it: ") + e.what());
    }
  }
  data::LoaderOptions grasp_loader = loader_options(options, options.seed + 3, ranks);
  grasp_loader.batches_per_epoch = options.grasp_batches_per_epoch;
  data::BatchLoader labelled(dataset, run.partition.labelled, true, grasp_loader);
  optim::Adam adam(trainable(model), {options.grasp_learning_rate});
  int first = 1;
  if (resume_in_grasp) {
    models::load_checkpoint(resume->path, *run.model, &adam);
    first = resume->epoch + 1;
  }
  if (options.patience > 0 && !run.validation.empty())
    context.converged = [&](const std::vector<EpochRecord>& history) {
      return epochs_since_best(history) >= options.patience;
    };
  auto* scale_decoder = entry->has_pretraining() && options.match_decoder_scale && !resume_in_grasp
                            ? dynamic_cast<models::Cascade*>(run.model.get())
                            : nullptr;
  const bool go_on = run_phase(
      "grasp", first, options.grasp_epochs, options.grasp_learning_rate, labelled, *run.model, adam,
      [&](const data::Batch& batch) {
        if (scale_decoder) {  // once, before the first step
          scale_decoder->match_decoder_output_scale(batch.input);
          scale_decoder = nullptr;
        }
        adam.zero_grad();
        const GraspLoss loss =
            grasp_loss(model.forward(batch.input), batch.targets, options.width_loss);
        return finish_step(loss.total,
                           {{"quality", loss.quality},
                            {"cos2", loss.cos2},
                            {"sin2", loss.sin2},
                            {"width", loss.width}},
                           batch, adam, ranks);
      },
      [&]() -> Metrics {
        if (run.validation.empty()) return {};
        // The root scores the validation images and tells the other ranks (same weights).
        std::vector<double> scores(3, 0.0);
        if (ranks.is_root()) {
          const detect::Evaluation e = validate(dataset, run.validation, run.model, options);
          scores = {e.summary.accuracy, e.summary.ci95.low, e.summary.ci95.high};
        }
        ranks.broadcast(scores);
        return {{"val_accuracy", scores[0]}, {"val_ci_low", scores[1]}, {"val_ci_high", scores[2]}};
      },
      run, context);
  if (go_on && folder) calibrate_widths(dataset, run, output.dir);
  return finish(go_on);
}
}  // namespace

TrainingRun train_two_phase(const data::GraspDataset& dataset,
                            const std::vector<std::size_t>& train, const TrainOptions& options,
                            const RunOutput& output, const EpochCallback& on_epoch,
                            const Communicator& ranks) {
  return run_training(dataset, train, options, output, on_epoch, ranks, nullptr);
}

TrainingRun resume_two_phase(const data::GraspDataset& dataset,
                             const std::vector<std::size_t>& train, const RunOutput& output,
                             const EpochCallback& on_epoch, const Communicator& ranks) {
  const RunRecord record = read_run(output.dir);
  ResumePoint resume;
  resume.path = output.dir / kLastCheckpoint;
  resume.phase = record.info.phase;
  resume.epoch = static_cast<int>(record.info.epoch);
  const auto value = [&](const char* key) -> const std::string& {
    const auto it = record.info.extra.find(key);
    if (it == record.info.extra.end())
      throw FileError(resume.path.string(), std::string("no metadata '") + key +
                                                "': not a checkpoint of a resumable run");
    return it->second;
  };
  resume.history = history_from_json(value("history"), resume.path.string());
  try {
    resume.state = json::parse(value("resume"));
  } catch (const json::exception& e) {
    throw FileError(resume.path.string(),
                    std::string("metadata 'resume' is not JSON: ") + e.what());
  }
  if (resume.phase != "pretrain" && resume.phase != "grasp")
    throw FileError(resume.path.string(),
                    "metadata phase '" + resume.phase + "' is neither pretrain nor grasp");
  const std::string stamp =
      training_images_stamp(dataset, train, phase_one_unlabelled(record.options, dataset));
  if (value("train_images") != stamp)
    throw ValueError("train: " + output.dir.string() + " was trained on " + value("train_images") +
                     ", not on these " + stamp);
  RunOutput continued = output;
  continued.info = record.info;
  for (const char* key : {"history", "resume", "val_accuracy"}) continued.info.extra.erase(key);
  return run_training(dataset, train, record.options, continued, on_epoch, ranks, &resume);
}

}  // namespace vqgrasp::train
