// The progress line's text: counts, percentage, rate, ETA.
#include <gtest/gtest.h>

#include <sstream>

#include "vqgrasp/support/progress.hpp"

namespace vqgrasp {

TEST(Progress, FormatsCountRateAndEta) {
  std::ostringstream out;
  ProgressLine line("train", 400, &out);
  EXPECT_EQ(line.format(100, 50.0, "loss 0.5"),
            "train 100/400 (25%) 2 it/s ETA 2:30 elapsed 0:50 loss 0.5");
}

TEST(Progress, UnknownTotalHasNoEta) {
  std::ostringstream out;
  ProgressLine line("scan", 0, &out);
  EXPECT_EQ(line.format(10, 4.0, ""), "scan 10 2.5 it/s elapsed 0:04");
}

TEST(Progress, FinishWritesOneLine) {
  std::ostringstream out;
  {
    ProgressLine line("load", 3, &out);
    line.update(3);
  }
  const std::string text = out.str();
  EXPECT_NE(text.find("load 3/3 (100%)"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find("load 3/3"), text.rfind("load 3/3")) << "final line printed twice: " << text;
}

TEST(Progress, DurationFormat) {
  EXPECT_EQ(format_duration(247), "4:07");
  EXPECT_EQ(format_duration(3909), "1:05:09");
  EXPECT_EQ(format_duration(-1), "?");
}

}  // namespace vqgrasp
