// Exact and rasterised IoU against hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "box.hpp"
#include "vqgrasp/grasp/iou.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::grasp {
namespace {

using test::box;
}  // namespace

TEST(IouExact, IdenticalIsOneWhicheverTheCornerOrder) {
  const GraspRectangle a = box(10, 20, 110, 40);
  const auto& c = a.corners();
  const GraspRectangle reversed({c[3], c[2], c[1], c[0]});
  EXPECT_DOUBLE_EQ(iou_exact(a, a), 1.0);
  EXPECT_NEAR(iou_exact(a, reversed), 1.0, 1e-12);
}

TEST(IouExact, ShiftedAlongEitherAxis) {
  const GraspRectangle a = box(0, 0, 100, 20);
  // Overlap 50 x 20 = 1000 of a union 3000.
  EXPECT_NEAR(iou_exact(a, a.translated({50, 0})), 1.0 / 3, 1e-12);
  // Overlap 100 x 10 = 1000 of a union 3000.
  EXPECT_NEAR(iou_exact(a, a.translated({0, -10})), 1.0 / 3, 1e-12);
  // Shifted by 25 and 5: overlap 75 x 15 = 1125, union 4000 - 1125.
  EXPECT_NEAR(iou_exact(a, a.translated({25, 5})), 1125.0 / 2875.0, 1e-12);
}

TEST(IouExact, SquareRotatedAboutItsCentreMatchesTheOctagonFormula) {
  // Two squares of side s = 2r sharing a centre, one turned by t: their intersection is an
  // octagon tangent to the circle of radius r whose side normals alternate gaps t and 90 - t,
  // so its area is 4 r^2 (tan(t / 2) + tan((90 - t) / 2)).
  const double r = 20;
  const GraspRectangle square = box(50 - r, 60 - r, 50 + r, 60 + r);
  for (double degrees : {10.0, 29.0, 31.0, 45.0, 80.0}) {
    const double t = degrees * kPi / 180;
    const double octagon = 4 * r * r * (std::tan(t / 2) + std::tan((kPi / 2 - t) / 2));
    const double expected = octagon / (2 * 4 * r * r - octagon);
    EXPECT_NEAR(iou_exact(square, square.rotated(t, square.centre())), expected, 1e-12) << degrees;
  }
}

TEST(IouExact, NestedIsTheAreaRatio) {
  const GraspRectangle outer = box(0, 0, 200, 40);
  const GraspRectangle inner = box(50, 10, 150, 30);
  EXPECT_DOUBLE_EQ(iou_exact(outer, inner), 0.25);
  EXPECT_DOUBLE_EQ(iou_exact(inner, outer), 0.25);
}

TEST(IouExact, DisjointAndTouchingAreZero) {
  const GraspRectangle a = box(0, 0, 10, 10);
  EXPECT_DOUBLE_EQ(iou_exact(a, a.translated({30, 0})), 0.0);
  EXPECT_DOUBLE_EQ(iou_exact(a, a.translated({10, 0})), 0.0);
}

TEST(IouExact, DegenerateRectanglesHaveZeroIou) {
  const GraspRectangle line = box(0, 5, 10, 5);  // zero jaw: a segment
  const GraspRectangle point(
      {cv::Point2d(3, 3), cv::Point2d(3, 3), cv::Point2d(3, 3), cv::Point2d(3, 3)});
  const GraspRectangle a = box(0, 0, 10, 10);
  EXPECT_DOUBLE_EQ(iou_exact(line, line), 0.0);
  EXPECT_DOUBLE_EQ(iou_exact(point, point), 0.0);
  EXPECT_DOUBLE_EQ(iou_exact(a, line), 0.0);
  EXPECT_DOUBLE_EQ(iou_exact(line, a), 0.0);
}

TEST(ClipConvex, KeepsTheOverlapOfTwoTriangles) {
  const std::vector<cv::Point2d> t1{{0, 0}, {4, 0}, {0, 4}};
  const std::vector<cv::Point2d> t2{{0, 0}, {4, 4}, {4, 0}};  // the other orientation
  // The overlap is the triangle (0, 0), (4, 0), (2, 2): area 4.
  EXPECT_NEAR(std::abs(signed_area(clip_convex(t1, t2))), 4.0, 1e-12);
}

TEST(IouRasterised, CountsPixelCentresInsideBothRectangles) {
  // Pixel centres on the border count: [0, 9] x [0, 4] holds 10 x 5 = 50 pixels.
  const GraspRectangle a = box(0, 0, 9, 4);
  EXPECT_DOUBLE_EQ(iou_rasterised(a, a), 1.0);
  // Shifted by 5: 5 x 5 = 25 shared of 15 x 5 = 75.
  EXPECT_DOUBLE_EQ(iou_rasterised(a, a.translated({5, 0})), 1.0 / 3);
  // At negative coordinates too.
  EXPECT_DOUBLE_EQ(iou_rasterised(a.translated({-20, -7}), a.translated({-15, -7})), 1.0 / 3);
  // Exact IoU of the same pair differs: overlap 4 x 4 of 9 x 4 + 9 x 4 - 16.
  EXPECT_NEAR(iou_exact(a, a.translated({5, 0})), 16.0 / 56.0, 1e-12);
  EXPECT_DOUBLE_EQ(iou_rasterised(a, a.translated({100, 0})), 0.0);
}

TEST(IouRasterised, ApproachesTheExactValueForLargeRectangles) {
  const GraspRectangle a = Grasp{{200.3, 150.7}, 0.4, 120, 60}.as_rectangle();
  const GraspRectangle b = a.rotated(0.3, {210, 140}).translated({7.5, -3.2});
  EXPECT_NEAR(iou_rasterised(a, b), iou_exact(a, b), 0.01);
  EXPECT_EQ(iou(a, b, IouMethod::kRasterised), iou_rasterised(a, b));
  EXPECT_EQ(iou(a, b, IouMethod::kExact), iou_exact(a, b));
}

}  // namespace vqgrasp::grasp
