// The training flags train_rggcnn2 and sweep_ratios share: what --augment and --zoom-min put
// into the training options, and the range --zoom-min is held to; what --precision puts there
// and the values it refuses.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include "training_flags.hpp"
#include "vqgrasp/core/conv_engine.hpp"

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

// The precision in effect by default (VQG_PRECISION's, else fp32); bf16 where the CPU has it
// (else fp32, which the run then records); the options carry the precision put in effect.
TEST(TrainingFlags, PrecisionIsTheOneInEffectUnlessAskedForAndBf16OnlyWhereItRuns) {
  const ConvPrecision before = conv_precision();
  EXPECT_EQ(parse({}).precision, before);
  EXPECT_EQ(parse({"--precision", "fp32"}).precision, ConvPrecision::fp32);
  EXPECT_EQ(conv_precision(), ConvPrecision::fp32);
  EXPECT_EQ(parse({}).precision, ConvPrecision::fp32);
  const train::TrainOptions bf16 = parse({"--precision", "bf16"});
  EXPECT_EQ(bf16.precision, bf16_available() ? ConvPrecision::bf16 : ConvPrecision::fp32);
  EXPECT_EQ(conv_precision(), bf16.precision);
  EXPECT_EQ(parse({}).precision, bf16.precision);
  set_conv_precision(before);
}

TEST(TrainingFlags, AnUnknownPrecisionIsRefusedNamingTheFlagAndTheChoices) {
  for (const char* bad : {"fp16", "BF16", ""}) {
    try {
      parse({"--precision", bad});
      ADD_FAILURE() << "--precision '" << bad << "' was taken";
    } catch (const CLI::ParseError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("--precision"), std::string::npos) << message;
      EXPECT_NE(message.find("fp32"), std::string::npos) << message;
      EXPECT_NE(message.find("bf16"), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace vqgrasp::tools
