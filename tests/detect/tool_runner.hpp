// Running a built tool from a test (its exit status, stdout and stderr), and a fixture that
// needs the real Cornell samples and gives each test a fresh temporary folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/tool_run.hpp"

namespace vqgrasp::testing {

/// Runs build/bin/<tool> with `arguments` (already shell-quoted) through the shell.
inline ToolRun run_tool(const std::string& tool, const std::string& arguments) {
  return run_command(std::string(VQG_BINARY_DIR) + "/bin/" + tool + " " + arguments);
}

/// The path in single quotes, for a shell command line.
inline std::string quoted(const std::filesystem::path& p) {
  return "'" + p.string() + "'";
}

/// ../shared/data/cornell/01: 20 real samples.
inline std::filesystem::path cornell_dir() {
  return std::filesystem::path(VQG_SHARED_DATA_DIR) / "cornell" / "01";
}

/// Skips (saying why) without the real samples; dir_ is an empty folder named after the test.
class CornellToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::is_directory(cornell_dir()))
      GTEST_SKIP() << "the real Cornell samples are not at " << cornell_dir();
    dir_ = std::filesystem::temp_directory_path() /
           ("vqg_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace vqgrasp::testing
