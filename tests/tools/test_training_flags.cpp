// The training flags train_rggcnn2 and sweep_ratios share: what --augment and --zoom-min put
// into the training options, and the range --zoom-min is held to.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include "training_flags.hpp"

namespace vqgrasp::tools {
namespace {

// Parses `args` as the shared flags would be on a tool's command line; the options they give.
train::TrainOptions parse(std::vector<std::string> args) {
  CLI::App app;
  train::TrainOptions options;
  TrainingFlags flags;
  add_training_flags(app, options, flags);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  app.parse(args);
  apply_training_flags(flags, options);
  return options;
}

TEST(TrainingFlags, AugmentZoomsByDefaultAsGgcnnAndZoomMinNarrowsIt) {
  const train::TrainOptions plain = parse({});
  EXPECT_FALSE(plain.sample.crop.random_zoom);
  EXPECT_FALSE(plain.sample.crop.random_rotate);
  const train::TrainOptions augmented = parse({"--augment"});
  EXPECT_TRUE(augmented.sample.crop.random_zoom);
  EXPECT_TRUE(augmented.sample.crop.random_rotate);
  EXPECT_DOUBLE_EQ(augmented.sample.crop.zoom_min, 0.5);
  EXPECT_DOUBLE_EQ(augmented.sample.crop.zoom_max, 1.0);
  const train::TrainOptions narrow = parse({"--augment", "--zoom-min", "0.8"});
  EXPECT_DOUBLE_EQ(narrow.sample.crop.zoom_min, 0.8);
  EXPECT_DOUBLE_EQ(parse({"--augment", "--zoom-min", "1"}).sample.crop.zoom_min, 1.0);
}

TEST(TrainingFlags, ZoomMinOutsideItsRangeIsAUsageError) {
  for (const char* bad : {"0", "1.5", "-0.5", "abc"})
    EXPECT_THROW(parse({"--augment", "--zoom-min", bad}), CLI::ParseError) << bad;
}

}  // namespace
}  // namespace vqgrasp::tools
