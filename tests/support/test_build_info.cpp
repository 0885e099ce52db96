// The build report names version, commit, build type, SIMD and threads; thread count is settable.
#include <gtest/gtest.h>

#include <regex>

#include "vqgrasp/support/build_info.hpp"
#include "vqgrasp/support/threads.hpp"
#include "vqgrasp/support/version.hpp"

namespace vqgrasp {

TEST(BuildInfo, DescribesTheBuild) {
  const std::string text = describe_build();
  EXPECT_NE(text.find(std::string("vqgrasp ") + kVersion), std::string::npos);
  EXPECT_NE(text.find("build type: "), std::string::npos);
  EXPECT_NE(text.find("simd: "), std::string::npos);
  EXPECT_NE(text.find("threads: "), std::string::npos);
  const BuildInfo info = build_info();
  EXPECT_GE(info.float_packet_size, 1);
  EXPECT_EQ(text.find("warning") != std::string::npos, !info.optimised);
  // The commit it was built from: the tests are built from a git checkout.
  EXPECT_TRUE(std::regex_match(info.commit, std::regex("[0-9a-f]{12}(-dirty)?"))) << info.commit;
  EXPECT_NE(text.find("commit: " + info.commit + "\n"), std::string::npos) << text;
}

TEST(Threads, SetAndRestore) {
  set_num_threads(1);
  EXPECT_EQ(num_threads(), 1);
  set_num_threads(0);
  EXPECT_GE(num_threads(), 1);
}

}  // namespace vqgrasp
