// The scoring loop over a dataset and its JSON and CSV reports.
#include "vqgrasp/detect/evaluation.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/support/progress.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::detect {
namespace {

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", 100 * fraction);
  return buffer;
}
}  // namespace

Predictor file_predictor(const PredictionFolder& folder) {
  return [folder](const data::Sample& s) -> std::optional<ImagePrediction> {
    std::optional<std::vector<grasp::GraspRectangle>> rectangles = folder.read(s.id, s.folder);
    if (!rectangles) return std::nullopt;
    ImagePrediction p;
    p.grasps = std::move(*rectangles);
    return p;
  };
}

Evaluation evaluate(const data::CornellDataset& dataset, const std::vector<std::size_t>& indices,
                    const Predictor& predict, const grasp::MetricOptions& options,
                    const ImageCallback& on_image) {
  Evaluation out;
  out.options = options;
  ProgressLine progress("evaluate", static_cast<std::int64_t>(indices.size()));
  std::vector<grasp::ImageScore> scores;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const data::Sample& sample = dataset[indices[k]];
    const std::optional<ImagePrediction> prediction = predict(sample);
    ImageResult result;
    result.id = "pcd" + sample.id;
    result.folder = sample.folder;
    result.missing = !prediction.has_value();
    result.score =
        grasp::score_image(prediction ? prediction->grasps : std::vector<grasp::GraspRectangle>{},
                           sample.positives, options);
    if (result.missing) out.missing.push_back(result.id);
    scores.push_back(result.score);
    out.images.push_back(result);
    if (on_image) on_image(sample, prediction ? &*prediction : nullptr, result, k);
    progress.update(static_cast<std::int64_t>(k + 1));
  }
  progress.finish();
  out.summary = grasp::summarise(scores);
  return out;
}

std::string to_json(const Evaluation& e, int indent) {
  nlohmann::ordered_json j;
  j["accuracy"] = e.summary.accuracy;
  j["ci95"] = {e.summary.ci95.low, e.summary.ci95.high};
  j["images"] = e.summary.images;
  j["successes"] = e.summary.successes;
  j["missing"] = e.missing;
  j["top_n"] = e.options.top_n;
  j["iou"] = e.options.iou_method == grasp::IouMethod::kExact ? "exact" : "rasterised";
  j["per_image"] = nlohmann::ordered_json::array();
  for (const ImageResult& r : e.images) {
    nlohmann::ordered_json row;
    row["id"] = r.id;
    row["success"] = r.score.success;
    row["best_iou"] = r.score.best_iou;
    if (std::isnan(r.score.angle_error))
      row["angle_error_deg"] = nullptr;
    else
      row["angle_error_deg"] = rad_to_deg(r.score.angle_error);
    row["missing"] = r.missing;
    j["per_image"].push_back(row);
  }
  return j.dump(indent);
}

std::string to_csv(const Evaluation& e) {
  std::ostringstream out;
  out.precision(17);
  out << "id,folder,success,best_iou,angle_error_deg,missing\n";
  for (const ImageResult& r : e.images) {
    out << r.id << ',' << r.folder << ',' << (r.score.success ? 1 : 0) << ',' << r.score.best_iou
        << ',';
    if (!std::isnan(r.score.angle_error)) out << rad_to_deg(r.score.angle_error);
    out << ',' << (r.missing ? 1 : 0) << '\n';
  }
  return out.str();
}

std::string describe(const Evaluation& e) {
  std::string text = "accuracy " + percent(e.summary.accuracy) + " (95% CI " +
                     percent(e.summary.ci95.low) + "-" + percent(e.summary.ci95.high) + ") over " +
                     std::to_string(e.summary.images) + " images (" +
                     std::to_string(e.summary.successes) + " successes)";
  if (!e.missing.empty()) {
    text += "; no prediction for " + std::to_string(e.missing.size()) + ":";
    for (const std::string& id : e.missing) text += " " + id;
  }
  return text;
}

}  // namespace vqgrasp::detect
