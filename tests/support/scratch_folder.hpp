// A folder of this test process's own under the temporary folder, for what a test writes and
// need not keep: made at first use, removed with everything in it when the process exits
// normally (ctest runs each test in a process of its own, so one test's files go with it).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace vqgrasp::testing {

inline const std::filesystem::path& process_scratch_folder() {
  struct Folder {
    std::filesystem::path path;
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder{[] {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("vqgrasp_test_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
  }()};
  return folder.path;
}

}  // namespace vqgrasp::testing
