// The shipped data folder is found, and missing files are named in the error.
#include <gtest/gtest.h>

#include <cstdlib>

#include "vqgrasp/support/data_paths.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

TEST(DataPaths, FindsTheDataFolder) {
  EXPECT_TRUE(std::filesystem::is_directory(data_dir()));
}

TEST(DataPaths, MissingFileIsNamed) {
  try {
    data_file("no/such/file.yaml");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/file.yaml"), std::string::npos) << e.what();
  }
}

TEST(DataPaths, CacheFollowsXdg) {
  setenv("XDG_CACHE_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(cache_dir(), std::filesystem::path("/tmp/xdg-test/vqgrasp"));
  unsetenv("XDG_CACHE_HOME");
}

}  // namespace vqgrasp
