// Running a built tool from a test (its exit status, stdout and stderr), and fixtures that need
// the real Cornell (or Jacquard) samples and give each test a fresh temporary folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>

#include "support/scratch_folder.hpp"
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

/// ../shared/data/jacquard_samples: 33 real Jacquard images of 7 objects.
inline std::filesystem::path jacquard_dir() {
  return std::filesystem::path(VQG_SHARED_DATA_DIR) / "jacquard_samples";
}

/// Skips (saying why) without `data`; dir_ is an empty folder named after the test, in this
/// test process's scratch folder.
class SharedDataToolTest : public ::testing::Test {
 protected:
  explicit SharedDataToolTest(std::filesystem::path data) : data_(std::move(data)) {}
  void SetUp() override {
    if (!std::filesystem::is_directory(data_))
      GTEST_SKIP() << "the real samples are not at " << data_;
    // In this process's own folder: tests of two suites may share a name and run at once.
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = process_scratch_folder() / (std::string(test->test_suite_name()) + "." + test->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path data_;
  std::filesystem::path dir_;
};

/// Needs the real Cornell samples.
class CornellToolTest : public SharedDataToolTest {
 protected:
  CornellToolTest() : SharedDataToolTest(cornell_dir()) {}
};

}  // namespace vqgrasp::testing
