// A full disk while train_rggcnn2 writes its checkpoint (a file size limit, ulimit -f, which the
// tools turn into write errors instead of SIGXFSZ): one clear error line naming the file, exit
// 1, the run folder's earlier checkpoint untouched and loadable, no temporary file left; and
// --resume with room again ends with the weights of an uninterrupted run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "training_tool.hpp"
#include "vqgrasp/models/checkpoint.hpp"

namespace vqgrasp::testing {
namespace {
namespace fs = std::filesystem;

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DiskFull, ACheckpointThatCannotBeWrittenLeavesTheLastOneIntact) {
  const fs::path reference = fresh_folder("full_reference");
  const ToolRun full = run_tool("train_rggcnn2", tiny_run_arguments(reference));
  ASSERT_EQ(full.status, 0) << full.err;

  const fs::path dir = fresh_folder("full_disk");
  const ToolRun first = run_tool("train_rggcnn2", tiny_run_arguments(dir) + " --stop-after 2");
  ASSERT_EQ(first.status, 0) << first.err;
  const fs::path last = dir / "last.safetensors";
  const std::string before = bytes_of(last);
  ASSERT_GT(before.size(), 64u * 1024u);

  // 64 KiB: the small files fit, a checkpoint does not.
  const ToolRun limited =
      run_command("ulimit -f 64; " + std::string(VQG_BINARY_DIR) + "/bin/train_rggcnn2 --resume " +
                  quoted(dir) + " --threads 1");
  EXPECT_EQ(limited.status, 1) << limited.err;
  const std::string last_line =
      limited.err.substr(limited.err.rfind('\n', limited.err.size() - 2) + 1);
  EXPECT_NE(last_line.find("train_rggcnn2: error: "), std::string::npos) << limited.err;
  EXPECT_NE(last_line.find("safetensors"), std::string::npos) << limited.err;
  EXPECT_NE(last_line.find("disk full"), std::string::npos) << limited.err;
  EXPECT_EQ(bytes_of(last), before);
  EXPECT_NO_THROW(models::read_checkpoint_info(last));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << "left behind: " << entry.path();

  const ToolRun again = run_tool("train_rggcnn2", "--resume " + quoted(dir) + " --threads 1");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(tensor_values(last), tensor_values(reference / "last.safetensors"));
}

}  // namespace
}  // namespace vqgrasp::testing
