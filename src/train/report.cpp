// The loss history, loss chart and run summary of a training run.
#include "vqgrasp/train/report.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "vqgrasp/io/line_chart.hpp"
#include "vqgrasp/io/png_file.hpp"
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
                   {"train_seconds", r.train_seconds},
                   {"allreduce_seconds", r.allreduce_seconds},
                   {"metrics", metrics}});
  }
  return out;
}

double images_per_second(std::size_t images, double seconds) {
  return seconds > 0 ? static_cast<double>(images) / seconds : 0.0;
}
}  // namespace

std::string history_json(const std::vector<EpochRecord>& history, int indent) {
  nlohmann::json phases = nlohmann::json::object();
  for (const EpochRecord& r : history) {
    nlohmann::json& p = phases[r.phase];
    if (p.is_null()) p = {{"epochs", 0}, {"images", 0}, {"seconds", 0.0}, {"train_seconds", 0.0}};
    p["epochs"] = p["epochs"].get<int>() + 1;
    p["images"] = p["images"].get<std::size_t>() + r.images;
    p["seconds"] = p["seconds"].get<double>() + r.seconds;
    p["train_seconds"] = p["train_seconds"].get<double>() + r.train_seconds;
  }
  for (auto& [phase, p] : phases.items())
    p["images_per_second"] =
        images_per_second(p["images"].get<std::size_t>(), p["train_seconds"].get<double>());
  return nlohmann::json{{"epochs", history_array(history)}, {"phases", phases}}.dump(indent);
}

std::vector<EpochRecord> history_from_json(const std::string& text, const std::string& source) {
  try {
    std::vector<EpochRecord> history;
    const nlohmann::json parsed = nlohmann::json::parse(text);
    for (const nlohmann::json& e : parsed.at("epochs")) {
      EpochRecord r;
      r.phase = e.at("phase").get<std::string>();
      r.epoch = e.at("epoch").get<int>();
      r.mean_loss = e.at("mean_loss").get<double>();
      r.images = e.at("images").get<std::size_t>();
      r.seconds = e.at("seconds").get<double>();
      r.train_seconds = e.at("train_seconds").get<double>();
      r.allreduce_seconds = e.value("allreduce_seconds", 0.0);  // absent before data parallelism
      for (const auto& [name, value] : e.at("metrics").items())
        r.metrics.emplace_back(name, value.get<double>());
      history.push_back(std::move(r));
    }
    return history;
  } catch (const nlohmann::json::exception& e) {
    throw FileError(source, std::string("the training history is not readable: ") + e.what());
  }
}

cv::Mat draw_loss_chart(const std::vector<EpochRecord>& history, const std::string& model,
                        double labelled_ratio, std::vector<cv::Rect>* plots) {
  std::vector<io::Series> series;
  for (const std::string phase : {"pretrain", "grasp"}) {
    io::Series s;
    s.label = phase == "pretrain" ? "phase 1: VQ-VAE" : "phase 2: grasp";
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
  io::ChartOptions losses{title, "epoch", "mean loss (log)", 800, 500, true};
  // Below it, when phase 2 was validated: the validation accuracy with its Wilson interval.
  io::Series accuracy;
  accuracy.label = "validation accuracy (95% CI)";
  for (const EpochRecord& r : history) {
    const std::optional<double> value = r.metric("val_accuracy");
    if (!value) continue;
    accuracy.x.push_back(r.epoch);
    accuracy.y.push_back(100 * *value);
    accuracy.y_low.push_back(100 * r.metric("val_ci_low").value_or(*value));
    accuracy.y_high.push_back(100 * r.metric("val_ci_high").value_or(*value));
  }
  io::ChartOptions validation{"phase 2: Cornell metric on the validation images", "epoch",
                              "accuracy (%)", 800, 400};
  io::ChartLayout top, below;
  cv::Mat chart = io::draw_line_chart(series, losses, &top);
  if (!accuracy.x.empty()) {
    // Drawn once to learn each one's margins, then both with the wider ones: one epoch axis.
    io::draw_line_chart({accuracy}, validation, &below);
    const auto right = [](const io::ChartLayout& l, int width) {
      return width - l.plot.x - l.plot.width;
    };
    losses.min_left = validation.min_left = std::max(top.plot.x, below.plot.x);
    losses.min_right = validation.min_right =
        std::max(right(top, losses.width), right(below, validation.width));
    chart = io::draw_line_chart(series, losses, &top);
    cv::vconcat(chart, io::draw_line_chart({accuracy}, validation, &below), chart);
    below.plot.y += losses.height;
  }
  if (plots) {
    *plots = {top.plot};
    if (!accuracy.x.empty()) plots->push_back(below.plot);
  }
  return chart;
}

void save_loss_chart(const std::filesystem::path& path, const std::vector<EpochRecord>& history,
                     const std::string& model, double labelled_ratio) {
  io::write_png(path, draw_loss_chart(history, model, labelled_ratio));
}

std::string run_summary_json(const TrainingRun& run, const TrainOptions& options,
                             const data::GraspDataset& dataset,
                             const std::filesystem::path& checkpoint, std::size_t held_out_images) {
  const auto names = [&dataset](const std::vector<std::size_t>& indices) {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i : indices) out.push_back(dataset[i].name);
    return out;
  };
  return nlohmann::json{{"checkpoint", checkpoint.string()},
                        {"model", options.model},
                        {"labelled_ratio", options.labelled_ratio},
                        {"precision", to_string(options.precision)},
                        {"labelled_images", run.partition.labelled.size()},
                        {"unlabelled_images", run.partition.unlabelled.size()},
                        {"held_out_images", held_out_images},
                        {"labelled_names", names(run.partition.labelled)},
                        {"unlabelled_names", names(run.partition.unlabelled)},
                        {"validation_names", names(run.validation)},
                        {"history", history_array(run.history)}}
      .dump();
}

}  // namespace vqgrasp::train
