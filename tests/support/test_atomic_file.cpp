// write_atomically: the new contents replace the old whole; a failed write (an exception from
// the writer, a folder that does not exist) leaves the old file untouched and no temporary
// behind, and names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/scratch_folder.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}
}  // namespace

TEST(AtomicFile, ReplacesTheFileWholeOrNotAtAll) {
  const fs::path dir = testing::process_scratch_folder();
  const fs::path path = dir / "notes.txt";
  write_text_atomically(path, "first");
  EXPECT_EQ(read(path), "first");
  write_text_atomically(path, "second, longer");
  EXPECT_EQ(read(path), "second, longer");
  EXPECT_THROW(write_atomically(path,
                                [](std::ostream& out) {
                                  out << "half";
                                  throw ValueError("the writer failed");
                                }),
               ValueError);
  EXPECT_EQ(read(path), "second, longer");
  EXPECT_EQ(files_in(dir), 1u);  // no temporary left behind
  try {
    write_text_atomically(dir / "missing" / "x.txt", "text");
    ADD_FAILURE() << "a file in a missing folder was written";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), (dir / "missing" / "x.txt").string());
  }
  fs::remove_all(dir);
}

}  // namespace vqgrasp
