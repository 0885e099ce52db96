// The Cornell rectangle metric: a predicted grasp is correct when its angle is within 30 degrees
// of a ground-truth rectangle's (modulo 180 degrees) and their IoU exceeds 0.25; an image is a
// success when its top-1 grasp (or any of its top N) is correct. Accuracy comes with a Wilson 95%
// interval.
#pragma once

#include <vector>

#include "vqgrasp/grasp/iou.hpp"
#include "vqgrasp/grasp/rectangle.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::grasp {

struct MetricOptions {
  double max_angle_difference = kPi / 6;  ///< radians, inclusive (GGCNN)
  double min_iou = 0.25;                  ///< the IoU must exceed it
  int top_n = 1;  ///< an image succeeds when any of its first top_n predictions is correct
  IouMethod iou_method = IouMethod::kExact;
  /// score_image rounds every true corner to a whole pixel first (half to even), as
  /// dougsm/ggcnn's and skumra's loaders do (rounded_to_pixels).
  bool round_truths = false;
};

/// |a - b| modulo pi, in [0, pi/2].
double angle_difference(double a, double b);

/// How one prediction compares with an image's ground truth.
struct GraspMatch {
  double best_iou = 0.0;     ///< highest IoU over truths within the angle limit; 0 if none
  double angle_error = 0.0;  ///< smallest angle_difference to any truth (radians); NaN if none
  bool correct = false;      ///< best_iou > min_iou
};

GraspMatch match_grasp(const GraspRectangle& prediction, const std::vector<GraspRectangle>& truths,
                       const MetricOptions& options = {});

/// The score of one image. With top_n > 1, best_iou and angle_error are the best over the
/// predictions considered (they may come from different predictions).
struct ImageScore {
  bool success = false;
  double best_iou = 0.0;
  double angle_error = 0.0;  ///< radians; NaN when there is no prediction or no truth
  int predictions = 0;       ///< how many predictions were considered (at most top_n)
};

/// `predictions` best first; an empty list scores as a failure.
ImageScore score_image(const std::vector<GraspRectangle>& predictions,
                       const std::vector<GraspRectangle>& truths,
                       const MetricOptions& options = {});

struct Interval {
  double low = 0.0;
  double high = 1.0;
};

/// Wilson score interval for `successes` out of `trials` at z = 1.96 (95%); [0, 1] for no trials.
Interval wilson_interval(int successes, int trials, double z = 1.959963984540054);

/// McNemar's exact two-sided p-value for two detectors scored on the same images: `only_first`
/// images only the first gets right, `only_second` only the second. Under "neither is better"
/// the discordant images split as Binomial(only_first + only_second, 1/2); p = min(1, twice the
/// smaller tail). 1 when there is no discordant image. Requires non-negative counts.
double mcnemar_exact_p(int only_first, int only_second);

struct AccuracySummary {
  int images = 0;
  int successes = 0;
  double accuracy = 0.0;  ///< successes / images (0 for no images)
  Interval ci95;
};

AccuracySummary summarise(const std::vector<ImageScore>& scores);

}  // namespace vqgrasp::grasp
