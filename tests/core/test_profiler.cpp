// The per-op profile counts forward calls and backward functions once each, not nested ops.
#include <gtest/gtest.h>

#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/profiler.hpp"

namespace vqgrasp {

TEST(Profiler, CountsOpsAndBackwardsOnce) {
  profiler::reset();
  profiler::enable();
  Tensor x = Tensor::ones({1, 2, 8, 8}, true);
  Tensor w = Tensor::ones({3, 2, 3, 3}, true);
  Tensor y = relu(conv2d(x, w, Tensor(), {1, 1, 1}));
  mean(y).backward();
  profiler::enable(false);
  std::map<std::string, std::int64_t> calls;
  for (const auto& s : profiler::snapshot()) calls[s.name] = s.calls;
  EXPECT_EQ(calls["conv2d"], 1);
  EXPECT_EQ(calls["relu"], 1);
  EXPECT_EQ(calls["conv2d backward"], 1);
  EXPECT_EQ(calls["relu backward"], 1);
  EXPECT_EQ(calls.count("backward"), 0u);  // the ops inside a backward are not counted again
  // 2 flops per multiply-add: 3 filters x 8x8 outputs x 2x3x3 taps, forward, then both
  // gradients in backward.
  const double forward_flops = 2.0 * 3 * 64 * 18;
  EXPECT_DOUBLE_EQ(profiler::total_flops(), 3 * forward_flops);
  const std::string table = profiler::table();
  EXPECT_NE(table.find("conv2d backward"), std::string::npos) << table;
  EXPECT_NE(table.find("total"), std::string::npos);
  profiler::reset();
  mean(relu(x));  // disabled: nothing recorded
  EXPECT_TRUE(profiler::snapshot().empty());
}

}  // namespace vqgrasp
