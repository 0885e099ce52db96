// Running train_rggcnn2 from a test on a tiny synthetic set (6 images at 64x64, RGGCNN2, 2 + 3
// epochs, one thread, one loader worker), and reading a run's final weights: shared by the
// fault tests (killed runs, a full disk, thread counts).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "detect/tool_runner.hpp"
#include "support/scratch_folder.hpp"
#include "vqgrasp/io/safetensors.hpp"

namespace vqgrasp::testing {

/// A fresh folder of this test process's own under the temporary folder.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path dir = process_scratch_folder() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

/// The tiny synthetic Cornell folder, made once per test process.
inline const std::filesystem::path& tiny_dataset() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fresh_folder("data");
    const ToolRun run =
        run_tool("make_synthetic_cornell", "--out " + quoted(d) + " --count 6 --seed 2");
    EXPECT_EQ(run.status, 0) << run.err;
    return d;
  }();
  return dir;
}

/// train_rggcnn2's arguments for a run of the tiny set into `out` (its options, not the path).
inline std::string tiny_run_arguments(const std::filesystem::path& out, int threads = 1) {
  return "--data " + quoted(tiny_dataset()) +
         " --split all --labelled-ratio 0.5 --pretrain-epochs 2 --epochs 3 --batch 3"
         " --crop 240 --size 64 --workers 1 --threads " +
         std::to_string(threads) + " --out " + quoted(out);
}

/// Every value of every tensor of a safetensors file, in the file's order.
inline std::vector<float> tensor_values(const std::filesystem::path& path) {
  std::vector<float> all;
  for (const auto& [name, t] : io::load_safetensors(path).tensors)
    for (float v : t.to_vector()) all.push_back(v);
  return all;
}

}  // namespace vqgrasp::testing
