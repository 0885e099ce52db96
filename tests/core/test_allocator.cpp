// Tensor storage: large blocks are reused after a tensor dies, and aligned for AVX-512.
#include <gtest/gtest.h>

#include <cstdint>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

TEST(StorageAllocator, ReusesLargeBlocksAndAligns) {
  release_cached_storage();
  const float* first = nullptr;
  {
    Tensor big = Tensor::empty({1 << 20});
    first = big.data();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(first) % 64, 0u);
  }
  EXPECT_EQ(cached_storage_bytes(), std::size_t(4) << 20);
  Tensor again = Tensor::zeros({1 << 20});
  EXPECT_EQ(again.data(), first);  // the same block, handed out again
  EXPECT_EQ(cached_storage_bytes(), 0u);
  for (float v : again.to_vector()) ASSERT_EQ(v, 0.0f);  // zeros() still zeroes
  release_cached_storage();
}

}  // namespace vqgrasp
