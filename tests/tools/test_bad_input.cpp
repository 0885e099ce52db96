// Every tool against the bad inputs a user gives it: missing, empty, truncated or corrupt files, a
// checkpoint of another model, an empty dataset, an output folder that cannot be made, values out
// of range, NaN in numeric files and flags, an unreachable pose. Each must exit 1 (runtime) or 2
// (usage) without crashing or hanging, with exactly one error line on stderr (its last) naming
// the input, and leave every file of the working folder as it was (nothing written, nothing
// damaged). The table in docs/reliability.md ("Bad input, every tool") is this test's output:
// a difference fails the test; VQG_UPDATE_DOCS=1 rewrites the table instead.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "data/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace vqgrasp::testing {
namespace {
namespace fs = std::filesystem;

const char* const kBegin = "<!-- bad-input table: written by tests/tools/test_bad_input.cpp -->";
const char* const kEnd = "<!-- end of the bad-input table -->";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file under `root` with its bytes: what a failed tool must leave as it was.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    files[e.path().string()] = e.is_regular_file() ? slurp(e.path()) : std::string("<folder>");
  return files;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
    text.replace(at, from.size(), to), at += to.size();
}

struct Case {
  std::string tool;
  std::string input;      // what is bad, as the table says it
  std::string arguments;  // with W for the working folder
  std::string named;      // the message must contain this (the file or the flag)
};

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path w = dir_.path();
    ASSERT_EQ(tool("make_synthetic_cornell", "--out W/data --count 6 --seed 1").status, 0);
    ASSERT_EQ(tool("train_rggcnn2",
                   "--model ggcnn2 --data W/data --epochs 1 --batch 2 --crop 240 "
                   "--size 32 --threads 1 --out W/run")
                  .status,
              0);
    ASSERT_EQ(tool("calibrate_mapping", "synthesize --output W/observations.csv").status, 0);
    ASSERT_EQ(tool("calibrate_mapping",
                   "fit --observations W/observations.csv --rigid-output W/rigid.yaml")
                  .status,
              0);
    const std::string checkpoint = slurp(w / "run" / "last.safetensors");
    dir_.write("empty.safetensors", "");
    dir_.write("truncated.safetensors", checkpoint.substr(0, 300));
    std::string corrupt = checkpoint;
    corrupt[10] = corrupt[11] = '\xff';  // inside the header's JSON
    dir_.write("corrupt.safetensors", corrupt);
    dir_.write("corrupt_run/last.safetensors", corrupt);
    dir_.write("not_a_folder", "a file\n");
    dir_.write("not_an_image.png", "not an image\n");
    fs::create_directories(w / "empty");
    dir_.write("sweep/ggcnn2-ratio0.3-seed1/result.json",
               R"({"model": "ggcnn2", "ratio": 0.3, "seed": 1, "fold": 0, "accuracy": 1, )"
               R"("ci95": [0.2, 1], "images": 1, "successes": 1, "labelled_images": 1, )"
               R"("best_val_accuracy": -1, "grasp_epochs": 1, "seconds": 1, )"
               R"("per_image": [{"id": "01/pcd0100", "success": true}]})");
    dir_.write("bad_sweep/ggcnn2-ratio0.3-seed1/result.json", R"({"model": "ggcnn2"})");
    fs::copy(w / "data", w / "bad_rectangles", fs::copy_options::recursive);
    dir_.write("bad_rectangles/01/pcd0100cpos.txt", "12.0 abc\n");
    std::string mapping = slurp(w / "rigid.yaml");  // its translation's first number made NaN
    const std::size_t number = mapping.find("data: [ ", mapping.find("translation:")) + 8;
    mapping.replace(number, mapping.find(',', number) - number, ".nan");
    dir_.write("nan_mapping.yaml", mapping);
    std::string camera =
        slurp(fs::path(VQG_SOURCE_DIR) / "data/cameras/realsense_d435_640x480.yaml");
    replace_all(camera, "data: [ 615.0,", "data: [ .nan,");
    dir_.write("nan_camera.yaml", camera);
    const fs::path torch = fs::path(VQG_SOURCE_DIR) / "tests/fixtures/torch";
    dir_.write("calls_os_system.pt", slurp(torch / "calls_os_system.pt"));
    dir_.write("other_network.pt", slurp(torch / "state_dict_zip.pt"));
    const std::vector<std::string> rows = lines_of(slurp(w / "observations.csv"));
    dir_.write("header_only.csv", rows.at(0) + "\n");
    dir_.write("nan_observations.csv", rows.at(0) + "\n" + rows.at(1) + "\nnan" +
                                           rows.at(2).substr(rows.at(2).find(',')) + "\n");
  }

  ToolRun tool(const std::string& name, std::string arguments) const {
    replace_all(arguments, "W/", dir_.path().string() + "/");
    return run_command("timeout 120 " + std::string(VQG_BINARY_DIR) + "/bin/" + name + " " +
                       arguments);
  }

  data::testing::TempDir dir_;
};

// The inputs, tool by tool. Image and flags that are fine are written out in full, so that each
// row has exactly one thing wrong.
std::vector<Case> cases() {
  const std::string data = "--data W/data ";
  const std::string train = "--model ggcnn2 --epochs 1 --batch 2 --crop 240 --size 32 ";
  const std::string image = "W/data/01/pcd0100r.png ";
  const std::string plan = "--image W/data/01/pcd0100r.png --checkpoint W/run/last.safetensors ";
  const std::string height = "--table-distance 0.8 --object-height 0.05 ";
  const std::string pixel =
      "plan --pixel 320,240 --angle 0 --opening 40 --depth 0.8 "
      "--object-height 0.05 ";
  return {
      {"train_rggcnn2", "--data: no such folder", train + "--data W/missing --out W/out",
       "missing"},
      {"train_rggcnn2", "--data: empty folder", train + "--data W/empty --out W/out", "empty"},
      {"train_rggcnn2", "--data: corrupt rectangle file",
       train + "--data W/bad_rectangles --out W/out", "pcd0100cpos.txt"},
      {"train_rggcnn2", "--labelled-ratio out of range", train + data + "--labelled-ratio 1.5",
       "--labelled-ratio"},
      {"train_rggcnn2", "--labelled-ratio NaN", train + data + "--labelled-ratio nan",
       "--labelled-ratio"},
      {"train_rggcnn2", "--batch 0", "--model ggcnn2 --batch 0 " + data, "--batch"},
      {"train_rggcnn2", "--zoom-min 0", "--model ggcnn2 --augment --zoom-min 0 " + data,
       "--zoom-min"},
      {"train_rggcnn2", "--lr NaN", train + data + "--lr nan --out W/out", "--lr"},
      {"train_rggcnn2", "--lr negative", train + data + "--lr -1 --out W/out", "lr"},
      {"train_rggcnn2", "--options not JSON", train + data + "--options '{not' --out W/out",
       "options"},
      {"train_rggcnn2", "--out under a regular file", train + data + "--out W/not_a_folder/run",
       "not_a_folder"},
      {"train_rggcnn2", "--pretrained: a checkpoint of another model",
       "--model rggcnn2 --epochs 1 --batch 2 --crop 240 --size 32 " + data +
           "--pretrained W/run/last.safetensors --out W/out",
       "last.safetensors"},
      {"train_rggcnn2", "--pretrained: truncated file",
       "--model rggcnn2 --epochs 1 --batch 2 --crop 240 --size 32 " + data +
           "--pretrained W/truncated.safetensors --out W/out",
       "truncated.safetensors"},
      {"train_rggcnn2", "--init: a checkpoint of another model",
       "--model ggcnn --init W/run/last.safetensors " + data + "--out W/out", "--init"},
      {"train_rggcnn2", "--resume: a folder without a run", "--resume W/empty", "last.safetensors"},
      {"train_rggcnn2", "--resume: corrupt checkpoint", "--resume W/corrupt_run",
       "last.safetensors"},
      {"evaluate_iou", "--checkpoint: no such file", data + "--checkpoint W/missing.safetensors",
       "missing.safetensors"},
      {"evaluate_iou", "--checkpoint: empty file", data + "--checkpoint W/empty.safetensors",
       "empty.safetensors"},
      {"evaluate_iou", "--checkpoint: truncated file",
       data + "--checkpoint W/truncated.safetensors", "truncated.safetensors"},
      {"evaluate_iou", "--checkpoint: corrupt header", data + "--checkpoint W/corrupt.safetensors",
       "corrupt.safetensors"},
      {"evaluate_iou", "--data: empty folder", "--data W/empty --checkpoint W/run", "empty"},
      {"evaluate_iou", "--predictions: empty folder", data + "--predictions W/empty", "empty"},
      {"evaluate_iou", "--predictions: empty folder, with --out",
       data + "--predictions W/empty --out W/eval", "empty"},
      {"evaluate_iou", "--out under a regular file",
       data + "--checkpoint W/run --out W/not_a_folder/eval", "not_a_folder"},
      {"evaluate_iou", "--top-n 0", data + "--checkpoint W/run --top-n 0", "--top-n"},
      {"evaluate_iou", "--width-calibration -1", data + "--checkpoint W/run --width-calibration -1",
       "--width-calibration"},
      {"evaluate_iou", "--protocol authors with --iou",
       data + "--checkpoint W/run --protocol authors --iou exact", "--protocol"},
      {"predict_grasp", "image: no such file", "W/missing.png --checkpoint W/run", "missing.png"},
      {"predict_grasp", "image: not an image", "W/not_an_image.png --checkpoint W/run",
       "not_an_image.png"},
      {"predict_grasp", "--checkpoint: truncated file",
       image + "--checkpoint W/truncated.safetensors", "truncated.safetensors"},
      {"predict_grasp", "--overlay under a regular file",
       image + "--checkpoint W/run/last.safetensors --overlay W/not_a_folder/o.png",
       "not_a_folder"},
      {"sweep_ratios", "--ratios out of range", data + "--ratios 2 --out W/out", "--ratios"},
      {"sweep_ratios", "--data: empty folder", "--data W/empty --out W/out", "empty"},
      {"sweep_ratios", "--label-next-from without its ratio",
       data + "--ratios 0.5 --label-next-from W/sweep --out W/out",
       "--label-next-from and --label-next-ratio go together"},
      {"sweep_ratios", "--label-next-from: no such sweep",
       "--epochs 1 --batch 2 --crop 240 --size 32 " + data +
           "--models ggcnn2 --ratios 0.5 --label-next-from W/missing --label-next-ratio 0.25 "
           "--out W/out",
       "missing"},
      {"sweep_ratios", "--out under a regular file",
       "--epochs 1 --batch 2 --crop 240 --size 32 " + data +
           "--models ggcnn2 --ratios 0.5 --out W/not_a_folder/sweep",
       "not_a_folder"},
      {"compare_sweeps", "first: no such folder", "W/missing W/sweep", "missing"},
      {"compare_sweeps", "second: no finished cell", "W/sweep W/empty", "empty"},
      {"compare_sweeps", "a cell's result.json without its fields", "W/sweep W/bad_sweep",
       "result.json"},
      {"compare_sweeps", "--out under a regular file", "W/sweep W/sweep --out W/not_a_folder/c.md",
       "not_a_folder"},
      {"cornell_info", "folder: no such folder", "W/missing", "missing"},
      {"cornell_info", "folder: empty", "W/empty", "empty"},
      {"cornell_info", "--sheet under a regular file", "W/data --sheet W/not_a_folder/s.png",
       "not_a_folder"},
      {"make_synthetic_cornell", "--out under a regular file", "--out W/not_a_folder/set --count 2",
       "not_a_folder"},
      {"make_synthetic_cornell", "--count 0", "--out W/out --count 0", "--count"},
      {"calibrate_mapping", "--observations: NaN",
       "fit --observations W/nan_observations.csv --rigid-output W/out.yaml",
       "nan_observations.csv"},
      {"calibrate_mapping", "--observations: header only",
       "fit --observations W/header_only.csv --rigid-output W/out.yaml", "header_only.csv"},
      {"calibrate_mapping", "--rigid-output under a regular file",
       "fit --observations W/observations.csv --rigid-output W/not_a_folder/r.yaml",
       "not_a_folder"},
      {"plan_grasp", "--mapping: NaN", plan + height + "--mapping W/nan_mapping.yaml",
       "nan_mapping.yaml"},
      {"plan_grasp", "--mapping: empty file", plan + height + "--mapping W/empty.safetensors",
       "empty.safetensors"},
      {"plan_grasp", "--camera: NaN",
       plan + height + "--mapping W/rigid.yaml --camera W/nan_camera.yaml", "nan_camera.yaml"},
      {"plan_grasp", "--table-distance NaN",
       plan + "--table-distance nan --object-height 0.05 --mapping W/rigid.yaml",
       "--table-distance"},
      {"plan_grasp", "no grasp reaches --min-quality",
       plan + height + "--mapping W/rigid.yaml --min-quality 5", "no_grasp"},
      {"baxter_kinematics", "ik: unreachable pose", "ik --position 5,5,5 --quaternion 0,1,0,0",
       "no IK solution"},
      {"baxter_kinematics", "ik: --position NaN", "ik --position nan,0,0 --quaternion 0,1,0,0",
       "--position"},
      {"baxter_kinematics", "fk: --joints of 3 numbers", "fk --joints 1,2,3", "--joints"},
      {"baxter_kinematics", "plan: --mapping NaN", pixel + "--mapping W/nan_mapping.yaml",
       "nan_mapping.yaml"},
      {"simulate_grasp_chain", "--checkpoint: corrupt header",
       "--scenes 2 --checkpoint W/corrupt.safetensors", "corrupt.safetensors"},
      {"simulate_grasp_chain", "--scenes 0", "--scenes 0", "--scenes"},
      {"import_checkpoint", "input: a pickle that calls os.system",
       "--model ggcnn2 W/calls_os_system.pt W/out.safetensors", "calls_os_system.pt"},
      {"import_checkpoint", "input: a state dict of another network",
       "--model ggcnn2 W/other_network.pt W/out.safetensors", "other_network.pt"},
      {"import_checkpoint", "input: not a torch file", "--model ggcnn W/not_an_image.png W/o.st",
       "not_an_image.png"},
      {"import_checkpoint", "--dilations of one number",
       "--model ggcnn2 --dilations 2 W/other_network.pt W/out.safetensors", "--dilations"},
      {"export_onnx", "checkpoint: truncated file", "W/truncated.safetensors W/out.onnx",
       "truncated.safetensors"},
      {"export_onnx", "--size too small", "--size 8 W/run/last.safetensors W/out.onnx", "--size"},
  };
}

bool is_error_line(const std::string& line) {
  return line.find(": error: ") != std::string::npos ||
         line.find(": usage error: ") != std::string::npos ||
         line.find(": not planned (") != std::string::npos;
}

// Markdown-safe and ASCII: a byte outside printable ASCII is written as \xNN.
std::string table_cell(const std::string& text) {
  std::string cell;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '|') {
      cell += "\\|";
    } else if (byte < 0x20 || byte > 0x7e) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      cell += escaped;
    } else {
      cell += c;
    }
  }
  return cell;
}

TEST_F(BadInput, EveryToolAnswersWithOneLineAndLeavesEverythingAsItWas) {
  const std::string root = dir_.path().string();
  std::string table =
      "| tool | bad input | exit | message (W: the working folder) |\n"
      "| --- | --- | --- | --- |\n";
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.tool + ": " + c.input);
    const std::map<std::string, std::string> before = snapshot(dir_.path());
    const ToolRun run = tool(c.tool, c.arguments);
    EXPECT_TRUE(run.status == 1 || run.status == 2) << "exit " << run.status << "\n" << run.err;
    const std::vector<std::string> lines = lines_of(run.err);
    int errors = 0;
    for (const std::string& line : lines) {
      errors += is_error_line(line);
      for (const char* crash :
           {"terminate", "Assertion", "Segmentation", "Sanitizer", "core dumped"})
        EXPECT_EQ(line.find(crash), std::string::npos) << line;
    }
    EXPECT_EQ(errors, 1) << run.err;
    ASSERT_FALSE(lines.empty());
    std::string message = lines.back();
    EXPECT_TRUE(is_error_line(message)) << "the error is not the last line:\n" << run.err;
    EXPECT_NE(message.find(c.named), std::string::npos) << "does not name '" << c.named << "'";
    EXPECT_TRUE(snapshot(dir_.path()) == before) << "the working folder changed";
    replace_all(message, root + "/", "W/");
    replace_all(message, root, "W");
    // A checkpoint records its data folder, so its header's length depends on W's path.
    message = std::regex_replace(message, std::regex("header length [0-9]+"), "header length H");
    message.erase(0, c.tool.size() + 2);  // "tool: "
    table += "| " + c.tool + " | " + table_cell(c.input) + " | " + std::to_string(run.status) +
             " | " + table_cell(message) + " |\n";
  }

  const fs::path doc = fs::path(VQG_SOURCE_DIR) / "docs" / "reliability.md";
  std::string text = slurp(doc);
  const std::size_t begin = text.find(kBegin), end = text.find(kEnd);
  ASSERT_TRUE(begin != std::string::npos && end != std::string::npos && begin < end)
      << doc << " has no bad-input table markers";
  const std::size_t from = begin + std::string(kBegin).size() + 1;
  const std::string committed = text.substr(from, end - from);
  if (std::getenv("VQG_UPDATE_DOCS") != nullptr) {
    text.replace(from, end - from, table);
    std::ofstream(doc, std::ios::binary) << text;
    return;
  }
  EXPECT_EQ(committed, table) << doc
                              << "'s bad-input table differs from what the tools answer; "
                                 "VQG_UPDATE_DOCS=1 ctest -R BadInput rewrites it";
}

}  // namespace
}  // namespace vqgrasp::testing
