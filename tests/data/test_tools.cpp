// The data tools as a user runs them: cornell_info's counts on the real samples (text and JSON),
// its contact sheet written outside the dataset folder only, and make_synthetic_cornell's output;
// exit codes 0 / 1 (runtime) / 2 (usage) with one line on stderr.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/tool_run.hpp"
#include "temp_dir.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/summary.hpp"

namespace vqgrasp::data {
namespace {
namespace fs = std::filesystem;

using vqgrasp::testing::ToolRun;

// Runs build/bin/<tool> with `args` (already shell-quoted where needed).
ToolRun run(const std::string& tool, const std::string& args) {
  return vqgrasp::testing::run_command(std::string(VQG_BINARY_DIR) + "/bin/" + tool + " " + args);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  return names;
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}
}  // namespace

TEST(CornellInfoTool, CountsTheRealFolderAsSourcesSays) {
  const fs::path root = testing::shared_cornell_dir();
  if (root.empty()) GTEST_SKIP() << "shared Cornell samples not found under " VQG_SHARED_DATA_DIR;
  const ToolRun r = run("cornell_info", "--json " + (root / "01").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // one JSON object alone on stdout
  for (const nlohmann::json& c : {j.at("total"), j.at("folders").at("01")}) {
    EXPECT_EQ(c.at("images"), 20);
    EXPECT_EQ(c.at("positive"), 92);
    EXPECT_EQ(c.at("negative"), 55);
    EXPECT_EQ(c.at("dropped_nan_positive"), 3);
    EXPECT_EQ(c.at("dropped_nan_negative"), 0);
    EXPECT_EQ(c.at("incomplete"), 0);
  }
  EXPECT_EQ(j.at("image_sizes").at("640x480"), 20);
  EXPECT_EQ(j.at("opening_px").at("n"), 92);
  const ToolRun text = run("cornell_info", (root / "01").string());
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("total        20        92        55        3        0           0"),
            std::string::npos)
      << text.out;
}

TEST(CornellInfoTool, WritesTheSheetOutsideTheDatasetOnly) {
  testing::TempDir dir;
  const fs::path set = dir.path() / "set";
  ASSERT_EQ(run("make_synthetic_cornell", "--out " + set.string() + " --count 3 --seed 2").status,
            0);
  const std::vector<std::string> before = listing(set);
  const fs::path sheet = dir.path() / "sheet.png";
  const ToolRun ok = run("cornell_info", set.string() + " --sheet " + sheet.string());
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(slurp(sheet).substr(1, 3), "PNG");
  EXPECT_GT(png_size(sheet).width, 300);
  const ToolRun inside =
      run("cornell_info", set.string() + " --sheet " + (set / "01" / "s.png").string());
  EXPECT_EQ(inside.status, 2);
  EXPECT_EQ(lines(inside.err), 1) << inside.err;
  EXPECT_NE(inside.err.find("never writes"), std::string::npos) << inside.err;
  EXPECT_EQ(listing(set), before);  // nothing was written into the dataset
}

TEST(CornellInfoTool, ErrorsAreOneLineWithRuntimeOrUsageStatus) {
  testing::TempDir dir;
  const ToolRun missing = run("cornell_info", (dir.path() / "nowhere").string());
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos);
  dir.write("bad/pcd0100cpos.txt", "1 1\n2 2\n");
  dir.write("bad/pcd0100r.png", "");
  const ToolRun bad = run("cornell_info", (dir.path() / "bad").string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("pcd0100cpos.txt:1:"), std::string::npos) << bad.err;
  EXPECT_EQ(run("cornell_info", "--no-such-option").status, 2);
  const ToolRun help = run("cornell_info", "--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--sheet"), std::string::npos);
  EXPECT_EQ(run("cornell_info", "--version").status, 0);
}

TEST(MakeSyntheticCornellTool, WritesANewFolderOnceAndReportsJson) {
  testing::TempDir dir;
  const fs::path set = dir.path() / "made";
  const ToolRun r =
      run("make_synthetic_cornell", "--json --count 4 --seed 8 --out " + set.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("path"), set.string());
  EXPECT_EQ(j.at("count"), 4);
  EXPECT_EQ(GraspDataset(set).size(), 4u);
  const ToolRun again = run("make_synthetic_cornell", "--count 4 --out " + set.string());
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("already exists"), std::string::npos) << again.err;
  EXPECT_EQ(run("make_synthetic_cornell", "--count 0 --out " + (dir.path() / "x").string()).status,
            2);
  EXPECT_EQ(run("make_synthetic_cornell", "--help").status, 0);
}

}  // namespace vqgrasp::data
