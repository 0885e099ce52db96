// The generator's streams: known answers computed from the published xoshiro256** and SplitMix64
// definitions (an independent Python evaluation), and the transforms' statistics.
#include <gtest/gtest.h>

#include <cmath>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

TEST(Generator, KnownAnswersForSeed42) {
  Generator gen(42);
  EXPECT_EQ(gen.next_u64(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(gen.next_u64(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(gen.next_u64(), 0xae17533239e499a1ULL);
  Generator again(42);
  EXPECT_FLOAT_EQ(again.uniform(), 0.08386296033859253f);
}

TEST(Generator, UniformAndNormalStatistics) {
  Generator gen(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0, nsum = 0, nsum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const float u = gen.uniform();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    sum += u;
    sum_sq += u * u;
    const double z = gen.normal();
    nsum += z;
    nsum_sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum_sq / n - 0.25, 1.0 / 12, 0.002);
  EXPECT_NEAR(nsum / n, 0.0, 0.01);
  EXPECT_NEAR(nsum_sq / n, 1.0, 0.02);
}

TEST(Generator, UniformIntCoversRangeWithoutBias) {
  Generator gen(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[gen.uniform_int(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Generator, ShuffleIsAPermutationAndSeeded) {
  std::vector<int> a(50), b;
  for (int i = 0; i < 50; ++i) a[i] = i;
  b = a;
  Generator g1(9), g2(9);
  g1.shuffle(a);
  g2.shuffle(b);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_NE(a, sorted);
}

// A generator set to another's saved state continues exactly its stream, the cached second
// normal of Box-Muller included; the all-zero state (xoshiro's fixed point) is refused.
TEST(Generator, StateRoundTripContinuesTheStream) {
  Generator gen(7);
  gen.next_u64();
  gen.normal();  // leaves a spare normal behind
  const Generator::State saved = gen.state();
  EXPECT_TRUE(saved.has_spare_normal);
  Generator copy(999);
  copy.set_state(saved);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(copy.normal(), gen.normal());
    EXPECT_EQ(copy.next_u64(), gen.next_u64());
  }
  EXPECT_THROW(copy.set_state(Generator::State{}), ValueError);
}

}  // namespace vqgrasp
