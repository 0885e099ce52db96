// The Cornell rectangle metric and its Wilson confidence interval.
#include "vqgrasp/grasp/metric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {

double angle_difference(double a, double b) {
  return std::abs(fold_angle(a - b));
}

GraspMatch match_grasp(const GraspRectangle& prediction, const std::vector<GraspRectangle>& truths,
                       const MetricOptions& options) {
  GraspMatch m;
  m.angle_error = std::numeric_limits<double>::quiet_NaN();
  for (const GraspRectangle& truth : truths) {
    const double gap = angle_difference(prediction.angle(), truth.angle());
    if (!(gap >= m.angle_error)) m.angle_error = gap;  // also replaces NaN
    if (gap <= options.max_angle_difference)
      m.best_iou = std::max(m.best_iou, iou(prediction, truth, options.iou_method));
  }
  m.correct = m.best_iou > options.min_iou;
  return m;
}

ImageScore score_image(const std::vector<GraspRectangle>& predictions,
                       const std::vector<GraspRectangle>& truths, const MetricOptions& options) {
  if (options.top_n < 1) throw ValueError("score_image: top_n must be at least 1");
  if (options.round_truths) {
    std::vector<GraspRectangle> rounded;
    for (const GraspRectangle& t : truths) rounded.push_back(rounded_to_pixels(t));
    MetricOptions o = options;
    o.round_truths = false;
    return score_image(predictions, rounded, o);
  }
  ImageScore s;
  s.angle_error = std::numeric_limits<double>::quiet_NaN();
  s.predictions = static_cast<int>(std::min<std::size_t>(predictions.size(), options.top_n));
  for (int i = 0; i < s.predictions; ++i) {
    const GraspMatch m = match_grasp(predictions[static_cast<std::size_t>(i)], truths, options);
    s.success = s.success || m.correct;
    s.best_iou = std::max(s.best_iou, m.best_iou);
    if (!(m.angle_error >= s.angle_error)) s.angle_error = m.angle_error;
  }
  return s;
}

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  if (successes < 0 || successes > trials)
    throw ValueError("wilson_interval: successes must lie in [0, trials]");
  const double n = trials, p = successes / n, z2 = z * z;
  const double denominator = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / denominator;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double mcnemar_exact_p(int only_first, int only_second) {
  if (only_first < 0 || only_second < 0)
    throw ValueError("mcnemar_exact_p: the discordant counts must be non-negative");
  const int n = only_first + only_second, k = std::min(only_first, only_second);
  // P(X <= k) for X ~ Binomial(n, 1/2), each term C(n, i) / 2^n through logarithms.
  double tail = 0.0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  return std::min(1.0, 2 * tail);
}

AccuracySummary summarise(const std::vector<ImageScore>& scores) {
  AccuracySummary s;
  s.images = static_cast<int>(scores.size());
  for (const ImageScore& score : scores) s.successes += score.success;
  s.accuracy = s.images > 0 ? static_cast<double>(s.successes) / s.images : 0.0;
  s.ci95 = wilson_interval(s.successes, s.images);
  return s;
}

}  // namespace vqgrasp::grasp
