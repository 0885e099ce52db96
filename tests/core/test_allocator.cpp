// Tensor storage: large blocks are reused after a tensor dies, by requests of any size they fit,
// free neighbours merge, the figures add up, and blocks are aligned for AVX-512.
#include <gtest/gtest.h>

#include <cstdint>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {
namespace {
constexpr std::int64_t kMiB = 1 << 18;  // floats in a mebibyte

// Blocks above 2 MiB get chunks of their own, so chunks left partly used by whatever ran
// before in this process (only small free parts) cannot serve them; the cached figures below are
// counted from what the cache held free at the start (`other`).
class StorageAllocator : public ::testing::Test {
 protected:
  void SetUp() override {
    release_cached_storage();
    other = cached_storage_bytes();
  }
  void TearDown() override { release_cached_storage(); }
  std::size_t other = 0;
};

TEST_F(StorageAllocator, ReusesLargeBlocksAndAligns) {
  const float* first = nullptr;
  {
    Tensor big = Tensor::empty({4 * kMiB});
    first = big.data();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(first) % 64, 0u);
  }
  EXPECT_EQ(cached_storage_bytes(), other + (std::size_t(4) << 20));
  Tensor again = Tensor::zeros({4 * kMiB});
  EXPECT_EQ(again.data(), first);  // the same block, handed out again
  EXPECT_EQ(cached_storage_bytes(), other);
  for (float v : again.to_vector()) ASSERT_EQ(v, 0.0f);  // zeros() still zeroes
}

TEST_F(StorageAllocator, AFreedBlockServesSmallerRequestsAndMergesBack) {
  const float* base = nullptr;
  { base = Tensor::empty({8 * kMiB}).data(); }
  const std::size_t held = storage_statistics().peak_held_bytes;
  {
    Tensor a = Tensor::empty({5 * kMiB});  // cut from the free 8 MiB, the rest stays free
    Tensor b = Tensor::empty({3 * kMiB});  // fits the rest exactly
    EXPECT_EQ(a.data(), base);
    EXPECT_EQ(b.data(), base + 5 * kMiB);
    EXPECT_EQ(cached_storage_bytes(), other);
    EXPECT_EQ(storage_statistics().peak_held_bytes, held);  // nothing new from the system
  }
  // Both freed: merged into one block again, which a request for all of it gets.
  EXPECT_EQ(cached_storage_bytes(), other + (std::size_t(8) << 20));
  Tensor whole = Tensor::empty({8 * kMiB});
  EXPECT_EQ(whole.data(), base);
}

TEST_F(StorageAllocator, TakesTheSmallestFreeBlockThatFits) {
  const float* small = nullptr;
  const float* large = nullptr;
  {
    Tensor s = Tensor::empty({4 * kMiB});
    Tensor l = Tensor::empty({6 * kMiB});
    small = s.data();
    large = l.data();
  }
  Tensor fits_small = Tensor::empty({4 * kMiB - 1000});
  Tensor fits_large = Tensor::empty({5 * kMiB});
  EXPECT_EQ(fits_small.data(), small);
  EXPECT_EQ(fits_large.data(), large);
}

TEST_F(StorageAllocator, CountsLiveAndHeldBytes) {
  const StorageStatistics before = storage_statistics();
  reset_peak_storage_statistics();
  {
    Tensor a = Tensor::empty({4 * kMiB});
    const StorageStatistics during = storage_statistics();
    EXPECT_EQ(during.live_bytes, before.live_bytes + (std::size_t(4) << 20));
    EXPECT_EQ(during.peak_live_bytes, during.live_bytes);
  }
  const StorageStatistics after = storage_statistics();
  EXPECT_EQ(after.live_bytes, before.live_bytes);
  EXPECT_EQ(after.peak_live_bytes, before.live_bytes + (std::size_t(4) << 20));
  EXPECT_EQ(after.cached_bytes, before.cached_bytes + (std::size_t(4) << 20));
  EXPECT_EQ(after.peak_held_bytes, after.live_bytes + after.cached_bytes);
  release_cached_storage();
  EXPECT_EQ(storage_statistics().cached_bytes, before.cached_bytes);
}

TEST_F(StorageAllocator, ReleaseKeepsChunksThatHoldATensor) {
  Tensor kept = Tensor::empty({4 * kMiB});
  { Tensor freed = Tensor::empty({4 * kMiB}); }
  const std::size_t cached = cached_storage_bytes();
  release_cached_storage();
  EXPECT_EQ(cached_storage_bytes(), cached - (std::size_t(4) << 20));
  kept.data()[123] = 2.0f;  // still usable
  EXPECT_EQ(kept.to_vector()[123], 2.0f);
}

}  // namespace
}  // namespace vqgrasp
