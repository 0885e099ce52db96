// A run folder's files: what each checkpoint carries, when best.safetensors is replaced, and
// reading a run back for resuming.
#include "vqgrasp/train/run_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/options_json.hpp"
#include "vqgrasp/train/report.hpp"

namespace vqgrasp::train {
namespace fs = std::filesystem;

RunRecord read_run(const fs::path& dir) {
  const fs::path path = dir / kLastCheckpoint;
  if (!fs::exists(path))
    throw FileError(path.string(), "no such file: the folder holds no run to resume");
  RunRecord record;
  record.info = models::read_checkpoint_info(path);
  const auto options = record.info.extra.find("train_options");
  if (options == record.info.extra.end())
    throw FileError(path.string(), "was not written by a training run (no 'train_options')");
  try {
    record.options = options_from_json(options->second, path.string());
  } catch (const ValueError& e) {
    throw FileError(path.string(), e.what());
  }
  return record;
}

std::string run_data_json(const RunData& data) {
  return nlohmann::json{{"spec", data.spec},
                        {"data", fs::absolute(data.data).string()},
                        {"dataset", data.dataset},
                        {"jacquard_depth", data.jacquard_depth}}
      .dump();
}

RunData run_data_from_json(const std::string& text, const std::string& file) {
  const nlohmann::json recorded = nlohmann::json::parse(text, nullptr, false);
  if (!recorded.is_object() || !recorded.contains("data") || !recorded.contains("spec") ||
      !recorded["data"].is_string() || !recorded["spec"].is_string())
    throw FileError(file, "metadata 'split' names no data folder and split");
  const auto text_of = [&](const char* key, const char* otherwise) {
    const auto it = recorded.find(key);
    return it != recorded.end() && it->is_string() ? it->get<std::string>()
                                                   : std::string(otherwise);
  };
  return {recorded["data"].get<std::string>(), recorded["spec"].get<std::string>(),
          text_of("dataset", ""), text_of("jacquard_depth", "perfect")};
}

namespace {
// "<n> <what>, fnv1a <FNV-1a 64 over the ids, each ended by a 0 byte>".
std::string ids_stamp(const std::vector<const data::Sample*>& samples, const char* what) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const data::Sample* s : samples)
    for (const char c : s->id + '\0')
      hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  char text[96];
  std::snprintf(text, sizeof text, "%zu %s, fnv1a %016llx", samples.size(), what,
                static_cast<unsigned long long>(hash));
  return text;
}
}  // namespace

std::string training_images_stamp(const data::GraspDataset& dataset,
                                  const std::vector<std::size_t>& train,
                                  const std::vector<data::Sample>& unlabelled) {
  std::vector<const data::Sample*> images, extra;
  for (std::size_t i : train) images.push_back(&dataset[i]);
  for (const data::Sample& s : unlabelled) extra.push_back(&s);
  const std::string stamp = ids_stamp(images, "images");
  return extra.empty() ? stamp : stamp + " and " + ids_stamp(extra, "without labels");
}

fs::path snapshot_path(const fs::path& dir, int epoch) {
  return dir / ("snapshot-epoch" + std::to_string(epoch) + ".safetensors");
}

RunFolder::RunFolder(const RunOutput& output, const TrainOptions& options,
                     const std::string& train_stamp)
    : dir_(output.dir),
      info_(output.info),
      options_(options),
      snapshot_epochs_(output.snapshot_epochs) {
  fs::create_directories(dir_);
  for (auto& [key, value] : data::preprocessing_metadata(options.sample)) info_.extra[key] = value;
  info_.labelled_ratio = options.labelled_ratio;
  info_.extra["train_options"] = options_json(options);
  info_.extra["lr_schedule"] = options.lr_schedule.to_string();
  info_.extra["train_images"] = train_stamp;
}

models::CheckpointInfo RunFolder::info_for(const EpochRecord& record,
                                           const std::vector<EpochRecord>& history) const {
  models::CheckpointInfo info = info_;
  info.phase = record.phase;
  info.epoch = record.epoch;
  info.extra["history"] = history_json(history);
  return info;
}

void RunFolder::save_epoch(const models::Model& model, const optim::Optimizer& optimizer,
                           const std::vector<EpochRecord>& history,
                           const std::string& resume_state) {
  const EpochRecord& record = history.back();
  models::CheckpointInfo info = info_for(record, history);
  if (record.phase == "grasp") {
    const std::optional<double> accuracy = record.metric("val_accuracy");
    const std::vector<EpochRecord> before(history.begin(), history.end() - 1);
    if (!accuracy || *accuracy >= best_val_accuracy(before)) {
      models::CheckpointInfo best = info;
      if (accuracy) best.extra["val_accuracy"] = nlohmann::json(*accuracy).dump();
      best.extra.erase("history");
      models::save_checkpoint(dir_ / kBestCheckpoint, model, best);
    }
    if (std::find(snapshot_epochs_.begin(), snapshot_epochs_.end(), record.epoch) !=
        snapshot_epochs_.end()) {
      models::CheckpointInfo snapshot = info;
      snapshot.extra.erase("history");
      models::save_checkpoint(snapshot_path(dir_, record.epoch), model, snapshot);
    }
  }
  info.extra["resume"] = resume_state;
  models::save_checkpoint(dir_ / kLastCheckpoint, model, info, &optimizer);
  write_text_atomically(dir_ / kHistoryFile, history_json(history, 2) + "\n");
  save_loss_chart(dir_ / kLossChart, history, options_.model, options_.labelled_ratio);
}

void RunFolder::save_pretrained(const models::VQVAE& vqvae,
                                const std::vector<EpochRecord>& history) {
  models::CheckpointInfo info = info_for(history.back(), history);
  info.extra.erase("train_options");  // not a run to resume: a model to start phase 2 from
  models::save_checkpoint(dir_ / kPretrainedCheckpoint, vqvae, info);
}

}  // namespace vqgrasp::train
