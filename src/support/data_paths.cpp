// Run-time lookup of shipped data files and of the cache folder.
#include "vqgrasp/support/data_paths.hpp"

#include <unistd.h>

#include <cstdlib>
#include <vector>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace fs = std::filesystem;

namespace {
fs::path executable_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}
}  // namespace

fs::path data_dir() {
  std::vector<fs::path> tried;
  if (const char* env = std::getenv("VQG_DATA_DIR"); env != nullptr && *env != '\0') {
    if (fs::is_directory(env)) return env;
    throw FileError(env, "VQG_DATA_DIR names no folder");
  }
  const fs::path exe_dir = executable_dir();
  if (!exe_dir.empty()) tried.push_back(exe_dir.parent_path() / "share" / "vqgrasp");
  tried.emplace_back(VQG_SOURCE_DATA_DIR);
  tried.emplace_back(VQG_INSTALL_DATA_DIR);
  for (const fs::path& candidate : tried)
    if (fs::is_directory(candidate)) return candidate;
  std::string list;
  for (const fs::path& candidate : tried) list += (list.empty() ? "" : ", ") + candidate.string();
  throw FileError(tried.front().string(),
                  "no vqgrasp data folder found (tried " + list + "; set VQG_DATA_DIR)");
}

fs::path data_file(const std::string& relative) {
  fs::path path = data_dir() / relative;
  if (!fs::exists(path)) throw FileError(path.string(), "shipped data file is missing");
  return path;
}

fs::path cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return fs::path(xdg) / "vqgrasp";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return fs::path(home) / ".cache" / "vqgrasp";
  return fs::temp_directory_path() / "vqgrasp-cache";
}

}  // namespace vqgrasp
