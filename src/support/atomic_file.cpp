// Temporary file, fsync, rename, fsync of the folder.
#include "vqgrasp/support/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace fs = std::filesystem;
namespace {
// fsync of a file or folder; false when it cannot be opened or synced.
bool sync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return false;
  const bool synced = ::fsync(fd) == 0;
  return ::close(fd) == 0 && synced;
}
}  // namespace

void write_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const fs::path temp =
      folder / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
  const auto fail = [&](const std::string& what) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw FileError(path.string(), what);
  };
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot create a file in " + folder.string() + ": " + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw;
    }
    out.flush();
    if (!out) fail("writing failed (disk full?); the old file is untouched");
  }
  if (!sync_path(temp, O_RDONLY))
    fail("cannot flush the new file to disk; the old one is untouched");
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) fail("cannot move the finished file into place: " + ec.message());
  sync_path(folder, O_RDONLY | O_DIRECTORY);  // the rename itself; best effort on odd filesystems
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace vqgrasp
