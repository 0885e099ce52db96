// GraspRectangle and Grasp: GGCNN's angle, opening and jaw; conversions; rotate, scale, translate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "vqgrasp/grasp/rectangle.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::grasp {
namespace {

GraspRectangle box(double x0, double y0, double x1, double y1) {
  return GraspRectangle(
      {cv::Point2d(x0, y0), cv::Point2d(x1, y0), cv::Point2d(x1, y1), cv::Point2d(x0, y1)});
}

// Smallest difference of two grasp angles modulo pi.
double angle_gap(double a, double b) {
  return std::abs(fold_angle(a - b));
}
}  // namespace

TEST(FoldAngle, LandsInHalfOpenRangeAndKeepsTheAngleModuloPi) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(-20.0, 20.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = any(rng);
    const double f = fold_angle(a);
    EXPECT_GE(f, -kPi / 2);
    EXPECT_LT(f, kPi / 2);
    const double turns = (a - f) / kPi;
    EXPECT_NEAR(turns, std::round(turns), 1e-9) << a;
  }
  EXPECT_DOUBLE_EQ(fold_angle(kPi / 2), -kPi / 2);
  EXPECT_DOUBLE_EQ(fold_angle(-kPi / 2), -kPi / 2);
  EXPECT_NEAR(fold_angle(kPi), 0.0, 1e-15);
}

TEST(GraspRectangle, AngleIsCounterClockwiseOnScreen) {
  // First edge pointing right: 0; pointing up-right on screen (y decreasing): +45 degrees.
  EXPECT_NEAR(box(0, 0, 10, 4).angle(), 0.0, 1e-12);
  GraspRectangle up_right(
      {cv::Point2d(0, 0), cv::Point2d(10, -10), cv::Point2d(12, -8), cv::Point2d(2, 2)});
  EXPECT_NEAR(up_right.angle(), kPi / 4, 1e-12);
  GraspRectangle down_right(
      {cv::Point2d(0, 0), cv::Point2d(10, 10), cv::Point2d(8, 12), cv::Point2d(-2, 2)});
  EXPECT_NEAR(down_right.angle(), -kPi / 4, 1e-12);
  // Pointing left is the same grasp as pointing right.
  EXPECT_NEAR(box(10, 0, 0, 4).angle(), 0.0, 1e-12);
}

TEST(GraspRectangle, OpeningIsTheFirstEdgeAndJawTheSecond) {
  // A Cornell rectangle as listed in pcd0132cpos.txt (x = column, y = row).
  GraspRectangle r({cv::Point2d(283, 286.999), cv::Point2d(284, 315), cv::Point2d(313, 314),
                    cv::Point2d(312, 285.999)});
  EXPECT_NEAR(r.opening(), std::hypot(1.0, 28.001), 1e-12);
  EXPECT_NEAR(r.jaw(), std::hypot(29.0, 1.0), 1e-12);
  EXPECT_NEAR(r.angle(), std::atan2(-28.001, 1.0), 1e-12);  // nearly vertical, just above -pi/2
  EXPECT_NEAR(r.centre().x, (283 + 284 + 313 + 312) / 4.0, 1e-12);
  EXPECT_NEAR(r.centre().y, (286.999 + 315 + 314 + 285.999) / 4.0, 1e-12);
}

TEST(GraspRectangle, AreaContainsAndBoundingBox) {
  const GraspRectangle r = box(2, 3, 12, 7);
  EXPECT_DOUBLE_EQ(r.area(), 40.0);
  EXPECT_TRUE(r.contains({7, 5}));
  EXPECT_TRUE(r.contains({2, 3}));  // corners and edges count as inside
  EXPECT_TRUE(r.contains({12, 5}));
  EXPECT_FALSE(r.contains({12.01, 5}));
  EXPECT_FALSE(r.contains({7, 2.99}));
  const GraspRectangle turned = r.rotated(0.3, r.centre());
  const cv::Rect2d b = turned.bounding_box();
  EXPECT_GT(b.width, 10.0);
  for (const cv::Point2d& c : turned.corners()) {
    EXPECT_GE(c.x, b.x - 1e-12);
    EXPECT_LE(c.x, b.x + b.width + 1e-12);
    EXPECT_GE(c.y, b.y - 1e-12);
    EXPECT_LE(c.y, b.y + b.height + 1e-12);
  }
  EXPECT_NEAR(r.rotated(0.3, {0, 0}).area(), 40.0, 1e-9);
}

TEST(Grasp, RoundTripsThroughTheRectangle) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(0, 600), ang(-kPi / 2, kPi / 2), len(5, 120);
  for (int i = 0; i < 200; ++i) {
    const Grasp g{{pos(rng), pos(rng)}, ang(rng), len(rng), len(rng)};
    const GraspRectangle r = g.as_rectangle();
    const Grasp back = r.as_grasp();
    EXPECT_NEAR(back.centre.x, g.centre.x, 1e-9);
    EXPECT_NEAR(back.centre.y, g.centre.y, 1e-9);
    EXPECT_LT(angle_gap(back.angle, g.angle), 1e-9);
    EXPECT_NEAR(back.opening, g.opening, 1e-9);
    EXPECT_NEAR(back.jaw, g.jaw, 1e-9);
    EXPECT_NEAR(r.area(), g.opening * g.jaw, 1e-6);
  }
}

TEST(GraspRectangle, MiddleThirdKeepsCentreAngleAndJaw) {
  const Grasp g{{100, 80}, 0.4, 60, 20};
  const Grasp third = g.as_rectangle().middle_third().as_grasp();
  EXPECT_NEAR(third.centre.x, 100, 1e-9);
  EXPECT_NEAR(third.centre.y, 80, 1e-9);
  EXPECT_NEAR(third.angle, 0.4, 1e-9);
  EXPECT_NEAR(third.opening, 20, 1e-9);
  EXPECT_NEAR(third.jaw, 20, 1e-9);
}

TEST(GraspRectangle, RotateScaleTranslate) {
  const GraspRectangle r = Grasp{{50, 40}, 0.2, 30, 10}.as_rectangle();
  const cv::Point2d pivot(10, 20);
  // A quarter turn counter-clockwise on screen sends (1, 0) from the pivot to (0, -1).
  const GraspRectangle unit({pivot + cv::Point2d(1, 0), pivot, pivot, pivot});
  EXPECT_NEAR(unit.rotated(kPi / 2, pivot).corner(0).x, pivot.x, 1e-12);
  EXPECT_NEAR(unit.rotated(kPi / 2, pivot).corner(0).y, pivot.y - 1, 1e-12);
  for (double a : {0.1, kPi / 2, kPi, 3 * kPi / 2, -0.7}) {
    const GraspRectangle t = r.rotated(a, pivot);
    EXPECT_LT(angle_gap(t.angle(), r.angle() + a), 1e-9) << a;
    EXPECT_NEAR(t.opening(), r.opening(), 1e-9);
    EXPECT_NEAR(cv::norm(t.centre() - pivot), cv::norm(r.centre() - pivot), 1e-9);
  }
  const GraspRectangle s = r.scaled(2.5, pivot);
  EXPECT_NEAR(s.opening(), 75, 1e-9);
  EXPECT_NEAR(s.jaw(), 25, 1e-9);
  EXPECT_LT(angle_gap(s.angle(), 0.2), 1e-9);
  EXPECT_NEAR(s.centre().x, pivot.x + 2.5 * (50 - pivot.x), 1e-9);
  const GraspRectangle m = r.translated({-5, 7});
  EXPECT_NEAR(m.centre().x, 45, 1e-9);
  EXPECT_NEAR(m.centre().y, 47, 1e-9);
  EXPECT_NEAR(m.angle(), r.angle(), 1e-12);
}

TEST(GraspRectangle, MeanCentreAndPixelsInside) {
  EXPECT_THROW(mean_centre({}), ValueError);
  const cv::Point2d c = mean_centre({box(0, 0, 10, 10), box(10, 0, 30, 10)});
  EXPECT_DOUBLE_EQ(c.x, 12.5);
  EXPECT_DOUBLE_EQ(c.y, 5.0);
  // Pixel centres are integer coordinates: columns 2..6 and rows 3..5.
  EXPECT_EQ(pixels_inside(box(2, 3, 6, 5), {100, 100}).size(), 15u);
  EXPECT_EQ(pixels_inside(box(1.5, 2.5, 6.5, 5.5), {100, 100}).size(), 15u);
  // Clipped to the image: columns 0..3 of 4, rows 0..1 of 2.
  EXPECT_EQ(pixels_inside(box(-5, -5, 10, 10), {4, 2}).size(), 8u);
  EXPECT_TRUE(pixels_inside(box(200, 200, 210, 210), {100, 100}).empty());
  // Corners far beyond an int (fuzz_rectangle_file's finding: the bounds were cast unclamped).
  EXPECT_EQ(pixels_inside(box(-1e45, -1e45, 1e45, 1e45), {4, 2}).size(), 8u);
  EXPECT_TRUE(pixels_inside(box(1e45, 0, 2e45, 10), {4, 2}).empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(pixels_inside(box(nan, 0, 10, 10), {4, 2}).empty());
}

}  // namespace vqgrasp::grasp
