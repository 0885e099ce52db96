// make_synthetic_cornell: writes the built-in synthetic dataset (Cornell layout and formats) into
// a new folder, or into the cache folder every tool uses by default.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "tool_app.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/support/progress.hpp"

int main(int argc, char** argv) {
  namespace data = vqgrasp::data;
  CLI::App app{
      "Write a synthetic Cornell-format grasping dataset (r.png, cpos.txt, cneg.txt, "
      "d.tiff in folders 01, 02, ...). Without --out it fills the cache folder the other "
      "tools read by default and prints its path.",
      "make_synthetic_cornell"};
  std::string out;
  bool json = false;
  std::uint64_t seed = 0;
  int count = 0;
  app.add_option("--out", out, "new folder to write (must not exist); default: the cache");
  auto* seed_opt =
      app.add_option("--seed", seed, "generator seed (default: data/synthetic/default.json)");
  auto* count_opt =
      app.add_option("--count", count, "number of images (default: data/synthetic/default.json)")
          ->check(CLI::Range(1, 9900));
  app.add_flag("--json", json, "print one JSON object on stdout");
  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    data::SyntheticOptions options = data::default_synthetic_options();
    if (*seed_opt) options.seed = seed;
    if (*count_opt) options.count = count;
    const auto start = std::chrono::steady_clock::now();
    std::optional<vqgrasp::ProgressLine> progress;  // only when images are actually written
    const auto report = [&](int done) {
      if (!progress) progress.emplace("synthetic images", options.count);
      progress->update(done);
    };
    std::filesystem::path path;
    if (out.empty()) {
      path = data::synthetic_dataset(options, report);
    } else {
      path = out;
      data::write_synthetic_dataset(path, options, report);
    }
    progress.reset();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (json) {
      std::cout << nlohmann::json{{"path", path.string()},
                                  {"seed", options.seed},
                                  {"count", options.count},
                                  {"generator_version", data::kSyntheticGeneratorVersion},
                                  {"seconds", seconds}}
                       .dump()
                << "\n";
    } else {
      std::cout << path.string() << "\n";
    }
    return 0;
  });
}
