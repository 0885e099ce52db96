// The helper process that reads camera and mapping files with OpenCV first (bug 20): one helper
// serves every file, a helper killed on a file OpenCV hangs on is replaced, and a forked copy of
// the process reads files with a helper of its own.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "support/scratch_folder.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {

// The processes whose parent is this one, from /proc/PID/stat ("pid (name) state ppid ...").
std::set<int> children() {
  std::set<int> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;  // the process has gone meanwhile
    const std::size_t end_of_name = line.rfind(')');
    if (end_of_name == std::string::npos) continue;
    char state = 0;
    int parent = 0;
    std::istringstream rest(line.substr(end_of_name + 1));
    if (rest >> state >> parent && parent == getpid() && state != 'Z')
      found.insert(std::stoi(name));
  }
  return found;
}

class OpenCvProbe : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path& dir = testing::process_scratch_folder();
    save_mapping(fit_rigid_mapping(synthesize_observations(SyntheticScene{}, 10, 1)),
                 (dir / "rigid.yaml").string());
    save_mapping(fit_affine_mapping(synthesize_observations(SyntheticScene{}, 10, 2)),
                 (dir / "affine.yaml").string());
    std::ofstream(dir / "hanging.yaml", std::ios::binary)
        << "%YAML:1.: {et7:05\x10 :%YAM{{\n   rows:@6\n{0e-0{{{{{{{{({{{{{{\n   rows:@6\n{0e-0101";
  }
  std::string file(const std::string& name) const {
    return (testing::process_scratch_folder() / name).string();
  }
};

TEST_F(OpenCvProbe, OneHelperServesEveryFile) {
  load_mapping(file("rigid.yaml"));
  const std::set<int> helper = children();
  ASSERT_EQ(helper.size(), 1u);
  for (int i = 0; i < 20; ++i) {
    load_mapping(file("affine.yaml"));
    load_mapping(file("rigid.yaml"));
  }
  EXPECT_EQ(children(), helper);
}

TEST_F(OpenCvProbe, AHelperKilledOnAHangingFileIsReplaced) {
  load_mapping(file("rigid.yaml"));
  const std::set<int> first = children();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_THROW(load_mapping(file("hanging.yaml")), FileError);
  EXPECT_TRUE(children().empty());  // killed and reaped, not left behind
  EXPECT_STREQ(mapping_kind(load_mapping(file("affine.yaml"))), "affine");
  const std::set<int> second = children();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_NE(second, first);
}

TEST_F(OpenCvProbe, AForkedCopyReadsWithAHelperOfItsOwn) {
  load_mapping(file("rigid.yaml"));
  const std::set<int> parents_helper = children();
  const pid_t copy = fork();
  ASSERT_GE(copy, 0);
  if (copy == 0) {
    // The parent's helper is not this copy's child: the copy must start one, and refuse the
    // hanging file with it, as the parent does.
    bool ok = std::string(mapping_kind(load_mapping(file("affine.yaml")))) == "affine";
    try {
      load_mapping(file("hanging.yaml"));
      ok = false;
    } catch (const FileError&) {
    }
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(copy, &status, 0), copy);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  load_mapping(file("affine.yaml"));
  EXPECT_EQ(children(), parents_helper);  // the parent's helper still serves it
}

}  // namespace
}  // namespace vqgrasp::kinematics
