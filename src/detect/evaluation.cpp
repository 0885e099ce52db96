// The scoring loop over a dataset and its JSON and CSV reports.
#include "vqgrasp/detect/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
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
// The p-quantile of sorted, non-empty `values`: linear interpolation between order statistics
// (numpy's default), so the median of an even count is the mean of the middle two.
double quantile(const std::vector<double>& values, double p) {
  const double position = p * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

// Minimum, median and maximum.
QualityPeaks spread(std::vector<double> values) {
  QualityPeaks q;
  q.images = values.size();
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  q.min = values.front();
  q.max = values.back();
  q.median = quantile(values, 0.5);
  return q;
}

// A JSON number, or null for NaN.
nlohmann::ordered_json number_or_null(double value) {
  return std::isnan(value) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(value);
}

// The quartiles.
OpeningRatios quartiles(std::vector<double> values) {
  OpeningRatios q;
  q.images = values.size();
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  q.q1 = quantile(values, 0.25);
  q.median = quantile(values, 0.5);
  q.q3 = quantile(values, 0.75);
  return q;
}

// The top-1 detection's opening over that of the true rectangle nearest it (by centre).
double opening_ratio(const std::vector<grasp::GraspRectangle>& detections,
                     const std::vector<grasp::GraspRectangle>& truths) {
  if (detections.empty() || truths.empty()) return std::nan("");
  const cv::Point2d centre = detections.front().centre();
  const grasp::GraspRectangle* nearest = &truths.front();
  for (const grasp::GraspRectangle& t : truths)
    if (cv::norm(t.centre() - centre) < cv::norm(nearest->centre() - centre)) nearest = &t;
  return nearest->opening() > 0 ? detections.front().opening() / nearest->opening() : std::nan("");
}

std::string fixed(double value, int decimals = 3) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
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

Evaluation evaluate(const data::GraspDataset& dataset, const std::vector<std::size_t>& indices,
                    const Predictor& predict, const grasp::MetricOptions& options,
                    const ImageCallback& on_image) {
  Evaluation out;
  out.options = options;
  ProgressLine progress("evaluate", static_cast<std::int64_t>(indices.size()));
  std::vector<grasp::ImageScore> scores;
  std::vector<double> peaks, ratios;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const data::Sample& sample = dataset[indices[k]];
    const std::optional<ImagePrediction> prediction = predict(sample);
    ImageResult result;
    result.id = sample.name;
    result.folder = sample.folder;
    result.missing = !prediction.has_value();
    result.score =
        grasp::score_image(prediction ? prediction->grasps : std::vector<grasp::GraspRectangle>{},
                           sample.positives, options);
    if (prediction) {
      result.detected = !prediction->grasps.empty();
      if (!result.detected) ++out.undetected;
      result.opening_ratio = opening_ratio(prediction->grasps, sample.positives);
      if (!std::isnan(result.opening_ratio)) ratios.push_back(result.opening_ratio);
      if (!prediction->maps.quality.empty()) {
        double peak = 0.0;
        cv::minMaxLoc(prediction->maps.quality, nullptr, &peak);
        result.quality_peak = peak;
        peaks.push_back(peak);
      }
    }
    if (result.missing) out.missing.push_back(result.id);
    scores.push_back(result.score);
    out.images.push_back(result);
    if (on_image) on_image(sample, prediction ? &*prediction : nullptr, result, k);
    progress.update(static_cast<std::int64_t>(k + 1));
  }
  progress.finish();
  out.summary = grasp::summarise(scores);
  out.quality_peaks = spread(peaks);
  out.opening_ratios = quartiles(ratios);
  return out;
}

std::string to_json(const Evaluation& e, int indent) {
  nlohmann::ordered_json j;
  j["accuracy"] = e.summary.accuracy;
  j["ci95"] = {e.summary.ci95.low, e.summary.ci95.high};
  j["images"] = e.summary.images;
  j["successes"] = e.summary.successes;
  j["missing"] = e.missing;
  j["undetected"] = e.undetected;
  j["quality_peak"] = {{"images", e.quality_peaks.images},
                       {"min", number_or_null(e.quality_peaks.min)},
                       {"median", number_or_null(e.quality_peaks.median)},
                       {"max", number_or_null(e.quality_peaks.max)}};
  j["opening_ratio"] = {{"images", e.opening_ratios.images},
                        {"q1", number_or_null(e.opening_ratios.q1)},
                        {"median", number_or_null(e.opening_ratios.median)},
                        {"q3", number_or_null(e.opening_ratios.q3)}};
  j["top_n"] = e.options.top_n;
  j["iou"] = e.options.iou_method == grasp::IouMethod::kExact ? "exact" : "rasterised";
  j["per_image"] = nlohmann::ordered_json::array();
  for (const ImageResult& r : e.images) {
    nlohmann::ordered_json row;
    row["id"] = r.id;
    row["success"] = r.score.success;
    row["best_iou"] = r.score.best_iou;
    row["angle_error_deg"] = number_or_null(rad_to_deg(r.score.angle_error));
    row["missing"] = r.missing;
    row["detected"] = r.detected;
    row["quality_peak"] = number_or_null(r.quality_peak);
    row["opening_ratio"] = number_or_null(r.opening_ratio);
    j["per_image"].push_back(row);
  }
  return j.dump(indent);
}

std::string to_csv(const Evaluation& e) {
  std::ostringstream out;
  out.precision(17);
  out << "id,folder,success,best_iou,angle_error_deg,missing,detected,quality_peak,opening_ratio\n";
  for (const ImageResult& r : e.images) {
    out << r.id << ',' << r.folder << ',' << (r.score.success ? 1 : 0) << ',' << r.score.best_iou
        << ',';
    if (!std::isnan(r.score.angle_error)) out << rad_to_deg(r.score.angle_error);
    out << ',' << (r.missing ? 1 : 0) << ',' << (r.detected ? 1 : 0) << ',';
    if (!std::isnan(r.quality_peak)) out << r.quality_peak;
    out << ',';
    if (!std::isnan(r.opening_ratio)) out << r.opening_ratio;
    out << '\n';
  }
  return out.str();
}

std::string describe(const Evaluation& e) {
  std::string text = "accuracy " + percent(e.summary.accuracy) + " (95% CI " +
                     percent(e.summary.ci95.low) + "-" + percent(e.summary.ci95.high) + ") over " +
                     std::to_string(e.summary.images) + " images (" +
                     std::to_string(e.summary.successes) + " successes)";
  text += "; no grasp detected on " + std::to_string(e.undetected) + " of " +
          std::to_string(e.images.size() - e.missing.size()) + " images";
  if (e.quality_peaks.images > 0)
    text += "; Q peak min " + fixed(e.quality_peaks.min) + ", median " +
            fixed(e.quality_peaks.median) + ", max " + fixed(e.quality_peaks.max);
  if (e.opening_ratios.images > 0)
    text += "; opening ratio median " + fixed(e.opening_ratios.median, 2) + " (quartiles " +
            fixed(e.opening_ratios.q1, 2) + "-" + fixed(e.opening_ratios.q3, 2) + ")";
  if (!e.missing.empty()) {
    text += "; no prediction for " + std::to_string(e.missing.size()) + ":";
    for (const std::string& id : e.missing) text += " " + id;
  }
  return text;
}

}  // namespace vqgrasp::detect
