// The batch loader on the real Jacquard samples: whole-image framing (the 1024x1024 image and its
// grasps resized to the network side together), memory that stays flat from epoch to epoch
// (images are read per batch, at most `prefetch` batches ahead), and the throughput it reaches,
// printed and recorded as test properties (docs/datasets.md quotes it).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <string>

#include "temp_dir.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/loader.hpp"
#include "vqgrasp/support/config.hpp"

namespace vqgrasp::data {
namespace {
namespace fs = std::filesystem;

// This process's resident memory in kB (VmRSS of /proc/self/status), or -1 without /proc.
long resident_kb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  long value = -1;
  while (status >> key) {
    if (key == "VmRSS:") {
      status >> value;
      return value;
    }
    status.ignore(4096, '\n');
  }
  return -1;
}

std::vector<std::size_t> all(const GraspDataset& d) {
  std::vector<std::size_t> v(d.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

// Images per second over one epoch of `loader` (epoch `e`).
double run_epoch(BatchLoader& loader, int e, std::size_t& images) {
  const auto start = std::chrono::steady_clock::now();
  loader.start_epoch(e);
  images = 0;
  while (auto b = loader.next()) images += b->indices.size();
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  return images / took.count();
}
}  // namespace

TEST(JacquardLoader, TheWholeImageAndItsGraspsAreResizedToTheNetworkSide) {
  const fs::path root = testing::shared_jacquard_dir();
  if (root.empty()) GTEST_SKIP() << "shared Jacquard samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root);
  LoaderOptions o;
  o.batch_size = 3;
  o.shuffle = false;
  o.sample.input = InputKind::kRgbd;
  o.sample.crop.crop_size = 300;  // ignored by whole-image framing
  o.sample.crop.output_size = 96;
  BatchLoader loader(d, {0, 1, 2}, true, o);
  loader.start_epoch(0);
  const std::optional<Batch> b = loader.next();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->input.shape(), (std::vector<std::int64_t>{3, 4, 96, 96}));
  EXPECT_EQ(b->targets.quality.shape(), (std::vector<std::int64_t>{3, 1, 96, 96}));
  const double scale = 96.0 / 1024.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const Sample& s = d[b->indices[k]];
    ASSERT_EQ(b->positives[k].size(), s.positives.size());
    for (std::size_t i = 0; i < s.positives.size(); i += 17) {
      const cv::Point2d c = s.positives[i].centre();
      const cv::Point2d expected((c.x - 511.5) * scale + 47.5, (c.y - 511.5) * scale + 47.5);
      EXPECT_NEAR(b->positives[k][i].centre().x, expected.x, 1e-6);
      EXPECT_NEAR(b->positives[k][i].centre().y, expected.y, 1e-6);
      EXPECT_NEAR(b->positives[k][i].opening(), s.positives[i].opening() * scale, 1e-6);
    }
  }
}

TEST(JacquardLoader, MemoryStaysFlatOverEpochsAndThroughputIsRecorded) {
  const fs::path root = testing::shared_jacquard_dir();
  if (root.empty()) GTEST_SKIP() << "shared Jacquard samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root);
  LoaderOptions o;
  o.batch_size = 8;
  o.workers = 2;
  o.prefetch = 2;
  o.sample.input = InputKind::kRgbd;
  o.sample.crop.output_size = 300;
  o.sample.crop.random_rotate = o.sample.crop.random_zoom = true;
  const long before = resident_kb();
  BatchLoader loader(d, all(d), true, o);
  std::size_t images = 0;
  double best = 0;
  long after_first = 0;
  for (int e = 0; e < 4; ++e) {
    best = std::max(best, run_epoch(loader, e, images));
    EXPECT_EQ(images, d.size());
    if (e == 0) after_first = resident_kb();
  }
  const long after_last = resident_kb();
  std::cerr << "Jacquard rgbd 1024 -> 300, batch 8, 2 workers: " << best << " images/s; resident "
            << before / 1024 << " MB before, " << after_first / 1024 << " MB after epoch 1, "
            << after_last / 1024 << " MB after epoch 4\n";
  RecordProperty("images_per_second", std::to_string(best));
  RecordProperty("resident_mb_before", std::to_string(before / 1024));
  RecordProperty("resident_mb_epoch4", std::to_string(after_last / 1024));
  if (before < 0) GTEST_SKIP() << "no /proc/self/status to read memory from";
  if (VQG_SANITIZED)
    GTEST_SKIP() << "resident memory says nothing in a sanitized build (ASan's quarantine keeps "
                    "freed blocks)";
  // Keeping the 33 decoded images (1024x1024 BGR + float depth, 7 MB each) would add 230 MB;
  // streaming holds at most `prefetch` batches (11 MB each at 8 x 4 x 300 x 300 floats, inputs
  // and targets) and the workers' decoding buffers, whatever the number of images read.
  EXPECT_LT(after_last - before, 120 * 1024);
  EXPECT_LT(after_last - after_first, 32 * 1024);
}

}  // namespace vqgrasp::data
