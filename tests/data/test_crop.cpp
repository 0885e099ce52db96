// The crop / rotate / zoom transform: windows clamped to the image, quarter turns exact on pixels,
// zoom about the window centre; and the property that target maps drawn from augmented rectangles
// equal the augmented maps (within a pixel at edges).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/data/crop.hpp"
#include "vqgrasp/grasp/target_maps.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {
const cv::Size kImage(640, 480);

cv::Mat random_image(cv::Size size, int type, std::uint64_t seed) {
  cv::Mat m(size, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

// True when the 3x3 neighbourhood of p in `map` holds a value other than map(p): an edge pixel.
bool at_edge(const cv::Mat& map, int y, int x) {
  const float v = map.at<float>(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int yy = y + dy, xx = x + dx;
      if (yy >= 0 && xx >= 0 && yy < map.rows && xx < map.cols && map.at<float>(yy, xx) != v)
        return true;
    }
  return false;
}
}  // namespace

TEST(CropTransform, WindowIsCentredOnThePointAndClampedToTheImage) {
  const CropOptions options;  // 300 x 300
  const CropTransform middle({320.4, 240}, kImage, options);
  EXPECT_EQ(middle.output_size(), 300);
  EXPECT_EQ(middle.apply({170, 90}), cv::Point2d(0, 0));
  const cv::Mat image = random_image(kImage, CV_8UC3, 1);
  const cv::Mat crop = middle.warp(image);
  EXPECT_EQ(cv::norm(crop, image(cv::Rect(170, 90, 300, 300)), cv::NORM_INF), 0.0);
  EXPECT_EQ(CropTransform({10, 5}, kImage, options).apply({0, 0}), cv::Point2d(0, 0));
  EXPECT_EQ(CropTransform({635, 479}, kImage, options).apply({340, 180}), cv::Point2d(0, 0));
  EXPECT_THROW(CropTransform({0, 0}, kImage, CropOptions{0}), ValueError);
}

TEST(CropTransform, QuarterTurnsMovePixelsExactly) {
  const cv::Mat image = random_image(kImage, CV_32FC1, 2);
  for (int turns = 1; turns < 4; ++turns) {
    const CropTransform t({300.3, 250.6}, kImage, CropOptions{}, turns);
    EXPECT_NEAR(t.rotation(), turns * kPi / 2, 1e-15);
    const cv::Mat out = t.warp(image);
    cv::Matx23d inverse;
    cv::invertAffineTransform(t.matrix(), inverse);
    int checked = 0;
    for (int y = 0; y < 300; y += 7)
      for (int x = 0; x < 300; x += 5) {
        const cv::Point2d src(inverse(0, 0) * x + inverse(0, 1) * y + inverse(0, 2),
                              inverse(1, 0) * x + inverse(1, 1) * y + inverse(1, 2));
        ASSERT_NEAR(src.x, std::round(src.x), 1e-9);
        const int sx = static_cast<int>(std::lround(src.x)),
                  sy = static_cast<int>(std::lround(src.y));
        if (sx < 0 || sy < 0 || sx >= kImage.width || sy >= kImage.height) continue;
        ASSERT_EQ(out.at<float>(y, x), image.at<float>(sy, sx)) << turns << " " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 1000);
  }
}

TEST(CropTransform, RotationTurnsGraspsCounterClockwiseAboutTheCentre) {
  const grasp::Grasp g{{330, 240}, 0.25, 40, 20};
  const CropTransform t({320, 240}, kImage, CropOptions{}, 1);
  const grasp::GraspRectangle r = t.apply(g.as_rectangle());
  EXPECT_NEAR(r.angle(), grasp::fold_angle(0.25 + kPi / 2), 1e-9);
  EXPECT_NEAR(r.opening(), 40, 1e-9);
  // 10 px right of the pivot becomes 10 px above it; the pivot (320, 240) lands at (150, 150).
  EXPECT_NEAR(r.centre().x, 150, 1e-9);
  EXPECT_NEAR(r.centre().y, 140, 1e-9);
}

TEST(CropTransform, ZoomMagnifiesAboutTheWindowCentreAndResizeScales) {
  const grasp::Grasp g{{340, 250}, -0.4, 30, 10};
  const CropTransform zoomed({320, 240}, kImage, CropOptions{}, 0, 0.5);
  EXPECT_DOUBLE_EQ(zoomed.length_scale(), 2.0);
  EXPECT_NEAR(zoomed.apply({319.5, 239.5}).x, 149.5, 1e-9);  // the window centre stays
  const grasp::GraspRectangle r = zoomed.apply(g.as_rectangle());
  EXPECT_NEAR(r.opening(), 60, 1e-9);
  EXPECT_NEAR(r.angle(), -0.4, 1e-9);
  EXPECT_NEAR(r.centre().x, 149.5 + 2 * 20.5, 1e-9);
  CropOptions small;
  small.output_size = 150;
  const CropTransform resized({320, 240}, kImage, small);
  EXPECT_EQ(resized.output_size(), 150);
  EXPECT_DOUBLE_EQ(resized.length_scale(), 0.5);
  EXPECT_NEAR(resized.apply({319.5, 239.5}).x, 74.5, 1e-9);
  EXPECT_EQ(resized.warp(random_image(kImage, CV_8UC3, 3)).size(), cv::Size(150, 150));
}

TEST(CropTransform, RandomDrawsAreSeededAndInRange) {
  CropOptions options;
  options.random_rotate = true;
  options.random_zoom = true;
  Generator a(7), b(7);
  bool seen[4] = {false, false, false, false};
  for (int i = 0; i < 200; ++i) {
    const CropTransform ta = CropTransform::random({320, 240}, kImage, options, a);
    const CropTransform tb = CropTransform::random({320, 240}, kImage, options, b);
    EXPECT_EQ(ta.rotation(), tb.rotation());
    EXPECT_EQ(ta.zoom(), tb.zoom());
    EXPECT_GE(ta.zoom(), 0.5);
    EXPECT_LE(ta.zoom(), 1.0);
    seen[static_cast<int>(std::lround(ta.rotation() / (kPi / 2)))] = true;
  }
  EXPECT_TRUE(seen[0] && seen[1] && seen[2] && seen[3]);
  options.zoom_min = 0.0;
  EXPECT_THROW(CropTransform::random({320, 240}, kImage, options, a), ValueError);
  const CropTransform plain = CropTransform::random({320, 240}, kImage, CropOptions{}, a);
  EXPECT_EQ(plain.rotation(), 0.0);
  EXPECT_EQ(plain.zoom(), 1.0);
}

// Property: drawing maps from augmented rectangles == augmenting maps drawn on the full image.
TEST(CropTransform, MapsOfAugmentedRectanglesEqualAugmentedMaps) {
  Generator rng(42);
  CropOptions options;
  options.random_rotate = true;
  options.random_zoom = true;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<grasp::GraspRectangle> rects;
    for (int k = 0; k < 5; ++k)
      rects.push_back(grasp::Grasp{{rng.uniform(220.0f, 420.0f), rng.uniform(140.0f, 340.0f)},
                                   rng.uniform(-1.5f, 1.5f),
                                   rng.uniform(20.0f, 80.0f),
                                   rng.uniform(10.0f, 30.0f)}
                          .as_rectangle());
    const CropTransform t = CropTransform::random(grasp::mean_centre(rects), kImage, options, rng);
    const int s = t.output_size();
    const grasp::TargetMaps full = grasp::draw_targets(rects, kImage);
    std::vector<grasp::GraspRectangle> moved;
    for (const auto& r : rects) moved.push_back(t.apply(r));
    const grasp::TargetMaps direct = grasp::draw_targets(moved, {s, s});
    const cv::Mat q = t.warp(full.quality, cv::INTER_NEAREST);
    const cv::Mat angle = t.warp(full.angle, cv::INTER_NEAREST);
    const cv::Mat width = t.warp(full.width, cv::INTER_NEAREST) * t.length_scale();
    int inside = 0, compared = 0;
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) {
        const float dq = direct.quality.at<float>(y, x);
        if (dq != q.at<float>(y, x)) {
          EXPECT_TRUE(at_edge(direct.quality, y, x) || at_edge(q, y, x))
              << "trial " << trial << " pixel " << x << "," << y << " is not at an edge";
          continue;
        }
        if (dq == 0.0f) continue;
        ++inside;
        if (at_edge(direct.angle, y, x) || at_edge(angle, y, x)) continue;
        ++compared;
        const double expected = grasp::fold_angle(angle.at<float>(y, x) + t.rotation());
        EXPECT_LT(std::abs(grasp::fold_angle(direct.angle.at<float>(y, x) - expected)), 1e-5);
        EXPECT_NEAR(direct.width.at<float>(y, x), width.at<float>(y, x), 1e-3);
      }
    EXPECT_GT(inside, 100) << trial;
    EXPECT_GT(compared, inside / 3) << trial;
  }
}

}  // namespace vqgrasp::data
