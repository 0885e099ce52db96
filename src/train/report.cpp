// The loss history, loss chart and run summary of a training run.
#include "vqgrasp/train/report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include "vqgrasp/io/line_chart.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {
namespace {
nlohmann::json history_array(const std::vector<EpochRecord>& history) {
  nlohmann::json out = nlohmann::json::array();
  for (const EpochRecord& r : history) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [name, value] : r.metrics) metrics[name] = value;
    out.push_back({{"phase", r.phase},
                   {"epoch", r.epoch},
                   {"mean_loss", r.mean_loss},
                   {"images", r.images},
                   {"seconds", r.seconds},
                   {"metrics", metrics}});
  }
  return out;
}
}  // namespace

std::string history_json(const std::vector<EpochRecord>& history, int indent) {
  return history_array(history).dump(indent);
}

void save_loss_chart(const std::filesystem::path& path, const std::vector<EpochRecord>& history,
                     const std::string& model, double labelled_ratio) {
  std::vector<io::Series> series;
  for (const std::string phase : {"pretrain", "grasp"}) {
    io::Series s{phase == "pretrain" ? "phase 1: VQ-VAE" : "phase 2: grasp", {}, {}};
    for (const EpochRecord& r : history)
      if (r.phase == phase && r.mean_loss > 0) {
        s.x.push_back(r.epoch);
        s.y.push_back(r.mean_loss);
      }
    if (!s.x.empty()) series.push_back(s);
  }
  char title[128];
  std::snprintf(title, sizeof title, "%s training loss (labelled ratio %.2f)", model.c_str(),
                labelled_ratio);
  cv::Mat chart = io::draw_line_chart(series, {title, "epoch", "mean loss (log)", 800, 500, true});
  // Below it, when phase 2 was validated: the validation accuracy and its Wilson interval.
  io::Series accuracy{"validation accuracy", {}, {}}, low{"95% CI low", {}, {}},
      high{"95% CI high", {}, {}};
  for (const EpochRecord& r : history)
    for (const auto& [name, value] : r.metrics) {
      io::Series* target = name == "val_accuracy"  ? &accuracy
                           : name == "val_ci_low"  ? &low
                           : name == "val_ci_high" ? &high
                                                   : nullptr;
      if (!target) continue;
      target->x.push_back(r.epoch);
      target->y.push_back(100 * value);
    }
  if (!accuracy.x.empty()) {
    const cv::Mat below = io::draw_line_chart(
        {accuracy, low, high},
        {"phase 2: Cornell metric on the validation images", "epoch", "accuracy (%)", 800, 400});
    cv::vconcat(chart, below, chart);
  }
  if (!cv::imwrite(path.string(), chart)) throw FileError(path.string(), "cannot write");
}

std::string run_summary_json(const TrainingRun& run, const TrainOptions& options,
                             const std::filesystem::path& checkpoint, std::size_t held_out_images) {
  return nlohmann::json{{"checkpoint", checkpoint.string()},
                        {"model", options.model},
                        {"labelled_ratio", options.labelled_ratio},
                        {"labelled_images", run.partition.labelled.size()},
                        {"unlabelled_images", run.partition.unlabelled.size()},
                        {"held_out_images", held_out_images},
                        {"history", history_array(run.history)}}
      .dump();
}

}  // namespace vqgrasp::train
