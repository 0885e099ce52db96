// The Cornell rectangle metric on hand-computed cases, and the Wilson interval.
#include <gtest/gtest.h>

#include <cmath>

#include "box.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::grasp {
namespace {
constexpr double kDegree = kPi / 180;

using test::box;
}  // namespace

TEST(AngleDifference, IsModuloHalfATurn) {
  EXPECT_NEAR(angle_difference(80 * kDegree, -80 * kDegree), 20 * kDegree, 1e-12);
  EXPECT_NEAR(angle_difference(0, kPi), 0.0, 1e-12);
  EXPECT_NEAR(angle_difference(10 * kDegree, 100 * kDegree), 90 * kDegree, 1e-12);
}

TEST(Metric, IdenticalIsCorrect) {
  const GraspRectangle a = box(0, 0, 100, 20);
  const GraspMatch m = match_grasp(a, {a});
  EXPECT_TRUE(m.correct);
  EXPECT_DOUBLE_EQ(m.best_iou, 1.0);
  EXPECT_DOUBLE_EQ(m.angle_error, 0.0);
}

TEST(Metric, ShiftedByHalfTheOpeningHasIouOneThird) {
  const GraspRectangle a = box(0, 0, 100, 20);
  const GraspMatch m = match_grasp(a.translated({50, 0}), {a});
  EXPECT_NEAR(m.best_iou, 1.0 / 3, 1e-12);
  EXPECT_TRUE(m.correct);
  EXPECT_FALSE(match_grasp(a.translated({80, 0}), {a}).correct);  // IoU 20 / 180
}

TEST(Metric, RotatedBy29DegreesPassesAnd31Fails) {
  const double r = 20;
  const GraspRectangle square = box(100 - r, 100 - r, 100 + r, 100 + r);
  const double t29 = 29 * kDegree, t31 = 31 * kDegree;
  const GraspMatch m29 = match_grasp(square.rotated(t29, square.centre()), {square});
  const GraspMatch m31 = match_grasp(square.rotated(-t31, square.centre()), {square});
  const double octagon = 4 * r * r * (std::tan(t29 / 2) + std::tan((kPi / 2 - t29) / 2));
  EXPECT_NEAR(m29.best_iou, octagon / (8 * r * r - octagon), 1e-12);
  EXPECT_TRUE(m29.correct);
  EXPECT_NEAR(m29.angle_error, t29, 1e-12);
  // The overlap would be large, but the angle is out of range: IoU reported as 0.
  EXPECT_DOUBLE_EQ(m31.best_iou, 0.0);
  EXPECT_NEAR(m31.angle_error, t31, 1e-12);
  EXPECT_FALSE(m31.correct);
}

TEST(Metric, NestedAtExactlyAQuarterIsNotCorrect) {
  const GraspRectangle outer = box(0, 0, 200, 40);
  EXPECT_FALSE(match_grasp(box(50, 10, 150, 30), {outer}).correct);  // IoU 0.25, not above
  const GraspMatch m = match_grasp(box(25, 5, 175, 35), {outer});    // 4500 / 8000
  EXPECT_NEAR(m.best_iou, 4500.0 / 8000.0, 1e-12);
  EXPECT_TRUE(m.correct);
}

TEST(Metric, DisjointAndDegenerateAreWrong) {
  const GraspRectangle a = box(0, 0, 100, 20);
  EXPECT_FALSE(match_grasp(a.translated({300, 0}), {a}).correct);
  const GraspRectangle flat = box(0, 10, 100, 10);
  const GraspMatch m = match_grasp(flat, {a, flat});
  EXPECT_DOUBLE_EQ(m.best_iou, 0.0);
  EXPECT_FALSE(m.correct);
}

TEST(Metric, BestIouIsTakenOverTruthsWithinTheAngleLimit) {
  const GraspRectangle a = box(0, 0, 100, 20);
  const GraspRectangle near_shift = a.translated({50, 0});                  // IoU 1/3, 0 deg
  const GraspRectangle turned = a.rotated(40 * kDegree, a.centre());        // big IoU, 40 deg
  const GraspRectangle turned_less = a.rotated(-20 * kDegree, a.centre());  // within the limit
  const GraspMatch m = match_grasp(a, {near_shift, turned});
  EXPECT_NEAR(m.best_iou, 1.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(m.angle_error, 0.0);
  const GraspMatch m2 = match_grasp(a, {turned, turned_less});
  EXPECT_NEAR(m2.angle_error, 20 * kDegree, 1e-12);
  EXPECT_NEAR(m2.best_iou, iou_exact(a, turned_less), 1e-15);
}

TEST(ScoreImage, TopOneOrAnyOfTopN) {
  const GraspRectangle truth = box(0, 0, 100, 20);
  const std::vector<GraspRectangle> predictions{truth.translated({300, 0}), truth};
  EXPECT_FALSE(score_image(predictions, {truth}).success);
  MetricOptions top2;
  top2.top_n = 2;
  const ImageScore s = score_image(predictions, {truth}, top2);
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.predictions, 2);
  EXPECT_DOUBLE_EQ(s.best_iou, 1.0);
  const ImageScore none = score_image({}, {truth});
  EXPECT_FALSE(none.success);
  EXPECT_EQ(none.predictions, 0);
  EXPECT_TRUE(std::isnan(none.angle_error));
  MetricOptions bad;
  bad.top_n = 0;
  EXPECT_THROW(score_image(predictions, {truth}, bad), ValueError);
}

TEST(ScoreImage, RasterisedOptionUsesPixelCounts) {
  const GraspRectangle truth = box(0, 0, 9, 4);
  MetricOptions raster;
  raster.iou_method = IouMethod::kRasterised;
  // Shifted by 5: rasterised IoU 1/3 (passes), exact 16/56 (also passes); by 6: 20/80 vs 12/60.
  EXPECT_NEAR(score_image({truth.translated({5, 0})}, {truth}, raster).best_iou, 1.0 / 3, 1e-12);
  EXPECT_NEAR(score_image({truth.translated({6, 0})}, {truth}, raster).best_iou, 0.25, 1e-12);
  EXPECT_NEAR(score_image({truth.translated({6, 0})}, {truth}).best_iou, 12.0 / 60.0, 1e-12);
}

// The authors' loaders round true corners half to even: a truth at x.5 moves to the even pixel.
TEST(ScoreImage, RoundedTruthsAsTheAuthorsLoadThem) {
  const GraspRectangle truth = box(10.5, 20.5, 19.5, 24.5);  // every corner at a half
  const GraspRectangle rounded = rounded_to_pixels(truth);
  for (const cv::Point2d& c : rounded.corners()) {
    EXPECT_EQ(std::fmod(c.x, 2.0), 0.0) << "half to even: " << c.x;
    EXPECT_EQ(std::fmod(c.y, 2.0), 0.0) << "half to even: " << c.y;
  }
  EXPECT_EQ(rounded.corner(2), cv::Point2d(20, 24));
  MetricOptions o;
  o.round_truths = true;
  EXPECT_DOUBLE_EQ(score_image({rounded}, {truth}, o).best_iou, 1.0);
  EXPECT_LT(score_image({rounded}, {truth}).best_iou, 1.0);
  o.iou_method = IouMethod::kRasterised;
  EXPECT_DOUBLE_EQ(score_image({rounded}, {truth}, o).best_iou, 1.0);
}

TEST(WilsonInterval, KnownValues) {
  // 8 of 10: p = 0.8, z = 1.96 -> [0.4902, 0.9433] (Wilson 1927 / standard tables).
  const Interval i = wilson_interval(8, 10);
  EXPECT_NEAR(i.low, 0.4902, 5e-4);
  EXPECT_NEAR(i.high, 0.9433, 5e-4);
  // All successes: the upper end is 1 and the lower n / (n + z^2).
  const Interval all = wilson_interval(20, 20);
  EXPECT_NEAR(all.high, 1.0, 1e-12);
  EXPECT_NEAR(all.low, 20 / (20 + 1.959963984540054 * 1.959963984540054), 1e-12);
  const Interval none = wilson_interval(0, 20);
  EXPECT_NEAR(none.low, 0.0, 1e-12);
  EXPECT_NEAR(none.high, 1 - all.low, 1e-12);
  EXPECT_THROW(wilson_interval(3, 2), ValueError);
}

TEST(McNemarExactP, KnownValues) {
  // Twice the smaller binomial tail of n = b + c fair coins: 1 of 7 -> 2 * 8 / 128; 0 of 12 ->
  // 2 / 4096; 10 of 30 -> 0.0987371467 (sums of binomial coefficients, computed exactly).
  EXPECT_NEAR(mcnemar_exact_p(1, 6), 0.125, 1e-12);
  EXPECT_NEAR(mcnemar_exact_p(6, 1), 0.125, 1e-12);
  EXPECT_NEAR(mcnemar_exact_p(0, 12), 2.0 / 4096, 1e-15);
  EXPECT_NEAR(mcnemar_exact_p(10, 20), 0.09873714670538902, 1e-12);
  EXPECT_EQ(mcnemar_exact_p(5, 5), 1.0);  // a tail above one half is capped
  EXPECT_EQ(mcnemar_exact_p(0, 0), 1.0);  // no discordant image: no evidence either way
  EXPECT_THROW(mcnemar_exact_p(-1, 3), ValueError);
}

TEST(Summarise, CountsSuccesses) {
  std::vector<ImageScore> scores(4);
  scores[1].success = scores[3].success = true;
  const AccuracySummary s = summarise(scores);
  EXPECT_EQ(s.images, 4);
  EXPECT_EQ(s.successes, 2);
  EXPECT_DOUBLE_EQ(s.accuracy, 0.5);
  EXPECT_LT(s.ci95.low, 0.5);
  EXPECT_GT(s.ci95.high, 0.5);
}

}  // namespace vqgrasp::grasp
