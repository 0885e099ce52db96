// The per-op profile counts forward calls and backward functions once each, not nested ops; the
// parts a forward pass names collect their ops' time, and their nodes' backwards.
#include <gtest/gtest.h>

#include <map>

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

TEST(Profiler, PartsCollectTheirOpsAndTheirBackwards) {
  profiler::reset();
  profiler::enable();
  Tensor x = Tensor::ones({1, 2, 8, 8}, true);
  Tensor w = Tensor::ones({3, 2, 3, 3}, true);
  Tensor y;
  {
    const profiler::Part part("features");
    y = conv2d(x, w, Tensor(), {1, 1, 1});
    {
      const profiler::Part inner("head");
      y = relu(y);
    }
    EXPECT_STREQ(profiler::current_part(), "features");
  }
  EXPECT_EQ(profiler::current_part(), nullptr);
  mean(y).backward();  // mean, outside every part, is "rest"
  profiler::enable(false);
  std::map<std::string, profiler::OpStats> parts;
  for (const auto& s : profiler::part_snapshot()) parts[s.name] = s;
  ASSERT_EQ(parts.size(), 6u) << profiler::parts_table();
  EXPECT_EQ(parts["features"].calls, 1);  // conv2d
  EXPECT_EQ(parts["head"].calls, 1);      // relu
  EXPECT_EQ(parts["features backward"].calls, 1);
  EXPECT_EQ(parts["head backward"].calls, 1);
  // mean's ops (however many it is built from), forward and backward.
  std::int64_t forward_calls = 0, backward_calls = 0;
  for (const auto& s : profiler::snapshot())
    (s.name.find(" backward") != std::string::npos ? backward_calls : forward_calls) += s.calls;
  EXPECT_GE(parts["rest"].calls, 1);
  EXPECT_EQ(parts["rest"].calls, forward_calls - 2);
  EXPECT_EQ(parts["rest backward"].calls, backward_calls - 2);
  EXPECT_DOUBLE_EQ(parts["features"].flops, 2.0 * 3 * 64 * 18);
  EXPECT_DOUBLE_EQ(parts["features backward"].flops, 2 * parts["features"].flops);
  double part_ms = 0, op_ms = 0;
  for (const auto& [name, s] : parts) part_ms += s.total_ms;
  for (const auto& s : profiler::snapshot()) op_ms += s.total_ms;
  EXPECT_NEAR(part_ms, op_ms, 1e-9 + 1e-9 * op_ms);  // every op's time in exactly one part
  EXPECT_NE(profiler::parts_table().find("features backward"), std::string::npos);
  profiler::reset();
  profiler::enable();
  mean(relu(x));  // no part named: no parts table
  profiler::enable(false);
  EXPECT_TRUE(profiler::part_snapshot().empty());
  profiler::reset();
}

}  // namespace vqgrasp
