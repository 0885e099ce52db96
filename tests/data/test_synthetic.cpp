// The synthetic dataset: deterministic by seed, in the Cornell layout read back by the same
// reader, grasps on the objects, and the cache folder filled atomically even by racing threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "temp_dir.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/sample_prep.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/data/synthetic_scene.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {
namespace fs = std::filesystem;

// Sets XDG_CACHE_HOME for the scope of a test.
class ScopedCache {
 public:
  explicit ScopedCache(const fs::path& dir) {
    if (const char* old = std::getenv("XDG_CACHE_HOME")) old_ = old;
    setenv("XDG_CACHE_HOME", dir.c_str(), 1);
  }
  ~ScopedCache() {
    if (old_.empty())
      unsetenv("XDG_CACHE_HOME");
    else
      setenv("XDG_CACHE_HOME", old_.c_str(), 1);
  }

 private:
  std::string old_;
};
}  // namespace

TEST(SyntheticScene, IsDeterministicBySeedAndIndex) {
  const SyntheticScene a = render_synthetic_scene(3, 5), b = render_synthetic_scene(3, 5);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  ASSERT_EQ(a.positives.size(), b.positives.size());
  for (std::size_t i = 0; i < a.positives.size(); ++i)
    EXPECT_EQ(a.positives[i].corners(), b.positives[i].corners());
  const SyntheticScene c = render_synthetic_scene(4, 5);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_L1), 0.0);
}

TEST(SyntheticScene, GraspsSitOnObjectsAndDepthSeesThem) {
  for (int index = 0; index < 12; ++index) {
    const SyntheticScene s = render_synthetic_scene(11, index);
    ASSERT_EQ(s.image.size(), cv::Size(640, 480));
    ASSERT_EQ(s.image.type(), CV_8UC3);
    ASSERT_EQ(s.depth.type(), CV_32FC1);
    EXPECT_GE(s.positives.size(), 1u) << index;
    EXPECT_LE(s.positives.size(), 16u);
    EXPECT_GE(s.negatives.size(), 1u) << index;
    EXPECT_EQ(s.object_id, index / kSyntheticImagesPerObject);
    double board = 0;
    cv::minMaxLoc(s.depth, nullptr, &board);  // the farthest point is the board
    for (const grasp::GraspRectangle& r : s.positives) {
      EXPECT_LE(r.opening(), 150.0);
      // Somewhere along the closing line between the fingers, the object stands above the board.
      const cv::Point2d a = (r.corner(3) + r.corner(0)) * 0.5,
                        b = (r.corner(1) + r.corner(2)) * 0.5;
      double nearest = board;
      for (int k = 1; k < 20; ++k) {
        const cv::Point2d p = a + (k / 20.0) * (b - a);
        nearest =
            std::min(nearest, static_cast<double>(s.depth.at<float>(cvRound(p.y), cvRound(p.x))));
      }
      EXPECT_LT(nearest, board - 0.012) << "index " << index;
    }
  }
  // Images of one object id share the kind of their main object.
  EXPECT_EQ(render_synthetic_scene(11, 0).object_kind, render_synthetic_scene(11, 3).object_kind);
}

// The positives cover a box's whole graspable length, a jaw apart at most, as a careful labeller
// marks it (generator version 2; version 1 put four at random places, so a detector that picked
// another part of the same box was scored wrong). Checked on the scenes whose only object is a
// box, so that every positive is across that box.
TEST(SyntheticScene, PositivesTileABoxAlongItsLength) {
  int boxes_alone = 0;
  for (int index = 0; index < 400 && boxes_alone < 12; ++index) {
    const SyntheticScene s = render_synthetic_scene(11, index);
    if (s.object_kind != "box") continue;
    // The objects are saturated colours on a grey board (a tool's grey head comes with a
    // coloured handle): one saturated component means no companion.
    cv::Mat hsv, labels;
    cv::cvtColor(s.image, hsv, cv::COLOR_BGR2HSV);
    cv::Mat saturation;
    cv::extractChannel(hsv, saturation, 1);
    if (cv::connectedComponents(saturation > 80, labels) != 2) continue;
    ++boxes_alone;
    // Along the box: perpendicular to the closing direction (the rectangles' mean angle).
    double c = 0, sn = 0;
    for (const grasp::GraspRectangle& r : s.positives) {
      c += std::cos(2 * r.angle());
      sn += std::sin(2 * r.angle());
    }
    const double along = std::atan2(sn, c) / 2 + kPi / 2;
    std::vector<double> positions;
    double jaw = 0;
    for (const grasp::GraspRectangle& r : s.positives) {
      positions.push_back(r.centre().x * std::cos(along) - r.centre().y * std::sin(along));
      jaw = std::max(jaw, r.jaw());
    }
    std::sort(positions.begin(), positions.end());
    for (std::size_t i = 1; i < positions.size(); ++i)
      EXPECT_LE(positions[i] - positions[i - 1], jaw + 0.5)
          << "index " << index << ": a gap along the box between positives " << i - 1 << " and "
          << i;
  }
  EXPECT_GE(boxes_alone, 12);
}

TEST(SyntheticDataset, PassesThroughTheReaderSplitsAndSamplePreparation) {
  testing::TempDir dir;
  const fs::path root = dir.path() / "set";
  int last = 0;
  write_synthetic_dataset(root, {7, 12}, [&](int done) { last = std::max(last, done); });
  EXPECT_EQ(last, 12);
  const GraspDataset d(root);
  ASSERT_EQ(d.size(), 12u);
  EXPECT_TRUE(d.incomplete().empty());
  EXPECT_EQ(d[0].id, "0100");
  EXPECT_EQ(d[0].folder, "01");
  const SyntheticScene first = render_synthetic_scene(7, 0);
  ASSERT_EQ(d[0].positives.size(), first.positives.size());
  EXPECT_NEAR(d[0].positives[0].corner(2).x, first.positives[0].corner(2).x, 5e-4);
  EXPECT_EQ(d[0].negatives.size(), first.negatives.size());
  const cv::Mat depth = load_depth(d[0]);
  EXPECT_LT(cv::norm(depth, first.depth, cv::NORM_INF), 1e-6);
  EXPECT_EQ(cv::norm(load_image(d[0]), first.image, cv::NORM_INF), 0.0);
  // z.txt names the objects: four images each.
  const std::vector<std::string> objects = object_ids(d, root / "z.txt");
  EXPECT_EQ(objects[0], "0");
  EXPECT_EQ(objects[11], "2");
  EXPECT_EQ(split_object_wise(objects, 0.67).test.size(), 4u);
  SampleOptions options;
  options.input = InputKind::kRgbd;
  Generator rng(1);
  const PreparedSample s = prepare_sample(d[3], options, true, rng);
  EXPECT_GT(cv::countNonZero(s.targets.quality), 20);
  EXPECT_THROW(write_synthetic_dataset(root, {7, 12}), FileError);  // never overwrites
  EXPECT_THROW(write_synthetic_dataset(dir.path() / "bad", {7, 0}), ValueError);
}

TEST(SyntheticDataset, CacheIsFilledOnceAtomicallyEvenByRacingThreads) {
  testing::TempDir dir;
  ScopedCache cache(dir.path());
  const SyntheticOptions options{21, 6};
  fs::path paths[2];
  std::thread a([&] { paths[0] = synthetic_dataset(options); });
  std::thread b([&] { paths[1] = synthetic_dataset(options); });
  a.join();
  b.join();
  EXPECT_EQ(paths[0], paths[1]);
  EXPECT_EQ(paths[0], dir.path() / "vqgrasp" / "synthetic-cornell-v2-seed21-n6");
  EXPECT_EQ(GraspDataset(paths[0]).size(), 6u);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "vqgrasp")) {
    ++entries;
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
  }
  EXPECT_EQ(entries, 1);
  // A second request finds it and writes nothing.
  const auto stamp = fs::last_write_time(paths[0] / "01" / "pcd0100r.png");
  bool called = false;
  EXPECT_EQ(synthetic_dataset(options, [&](int) { called = true; }), paths[0]);
  EXPECT_FALSE(called);
  EXPECT_EQ(fs::last_write_time(paths[0] / "01" / "pcd0100r.png"), stamp);
}

TEST(SyntheticDataset, DefaultsShipInTheDataFolder) {
  const SyntheticOptions o = default_synthetic_options();
  EXPECT_GE(o.count, 200);
  EXPECT_GT(o.seed, 0u);
}

}  // namespace vqgrasp::data
