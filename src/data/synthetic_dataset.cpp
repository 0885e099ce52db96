// Writing the synthetic dataset in the Cornell layout, and its cache folder.
#include "vqgrasp/data/synthetic_dataset.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/data/synthetic_scene.hpp"
#include "vqgrasp/support/data_paths.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/progress.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::data {
namespace fs = std::filesystem;

namespace {
constexpr int kFirstId = 100;  // Cornell's numbering: folder 01 holds pcd0100 ... pcd0199

std::string four_digits(int id) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%04d", id);
  return buffer;
}

void write_image(const fs::path& path, const cv::Mat& image, const std::vector<int>& params = {}) {
  if (!cv::imwrite(path.string(), image, params))
    throw FileError(path.string(), "cannot write image");
}

// Renders image `index` and writes its four files; returns its z.txt line.
std::string write_sample(const fs::path& root, const SyntheticOptions& options, int index) {
  const SyntheticScene scene = render_synthetic_scene(options.seed, index);
  const int id = kFirstId + index;
  const std::string folder = four_digits(id).substr(0, 2);
  const fs::path stem = root / folder / ("pcd" + four_digits(id));
  write_image(stem.string() + "r.png", scene.image, {cv::IMWRITE_PNG_COMPRESSION, 3});
  write_image(stem.string() + "d.tiff", scene.depth);
  write_rectangle_file(stem.string() + "cpos.txt", scene.positives);
  write_rectangle_file(stem.string() + "cneg.txt", scene.negatives);
  return four_digits(id) + " " + std::to_string(scene.object_id) + " " + scene.object_kind + "\r\n";
}

void write_all(const fs::path& root, const SyntheticOptions& options,
               const SyntheticProgress& progress) {
  for (int id = kFirstId; id < kFirstId + options.count; id += 100)
    fs::create_directories(root / four_digits(id).substr(0, 2));
  std::vector<std::string> object_lines(static_cast<std::size_t>(options.count));
  std::atomic<int> done{0};
  std::exception_ptr failure;
  std::mutex mutex;
#pragma omp parallel for schedule(dynamic) num_threads(num_threads())
  for (int i = 0; i < options.count; ++i) {
    try {
      object_lines[static_cast<std::size_t>(i)] = write_sample(root, options, i);
      const int finished = ++done;
      std::lock_guard<std::mutex> lock(mutex);
      if (progress) progress(finished);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  std::ofstream z(root / "z.txt", std::ios::binary);
  for (const std::string& line : object_lines) z << line;
  if (!z) throw FileError((root / "z.txt").string(), "cannot write file");
}

// Generates into a temporary sibling of `dir` and renames it; false when `dir` appeared meanwhile
// (another process published the same dataset first).
bool generate_and_publish(const fs::path& dir, const SyntheticOptions& options,
                          const SyntheticProgress& progress) {
  if (options.count < 1 || options.count > 9900)
    throw ValueError("synthetic dataset: count " + std::to_string(options.count) +
                     " is outside 1 ... 9900");
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  std::error_code made;
  fs::create_directories(parent, made);
  if (made) throw FileError(parent.string(), "cannot create folder: " + made.message());
  std::random_device rd;
  const fs::path temp = parent / (dir.filename().string() + ".partial-" + std::to_string(getpid()) +
                                  "-" + std::to_string(rd()));
  const auto discard = [&] {
    std::error_code ignored;
    fs::remove_all(temp, ignored);
  };
  try {
    write_all(temp, options, progress);
  } catch (const fs::filesystem_error& e) {  // as a vqgrasp error naming the path
    discard();
    throw FileError(e.path1().string(), e.code().message());
  } catch (...) {
    discard();
    throw;
  }
  std::error_code ec;
  fs::rename(temp, dir, ec);
  if (!ec) return true;
  discard();
  if (fs::is_directory(dir)) return false;
  throw FileError(dir.string(), "cannot rename " + temp.string() + " into place: " + ec.message());
}
}  // namespace

SyntheticOptions default_synthetic_options() {
  const fs::path path = data_file("synthetic/default.json");
  std::ifstream in(path);
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return {j.at("seed").get<std::uint64_t>(), j.at("count").get<int>()};
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path.string(), std::string("malformed: ") + e.what());
  }
}

void write_synthetic_dataset(const fs::path& dir, const SyntheticOptions& options,
                             const SyntheticProgress& progress) {
  if (fs::exists(dir)) throw FileError(dir.string(), "already exists (choose a new folder)");
  if (!generate_and_publish(dir, options, progress))
    throw FileError(dir.string(), "was created by someone else while generating");
}

fs::path synthetic_dataset(const SyntheticOptions& options, const SyntheticProgress& progress) {
  const fs::path dir =
      cache_dir() / ("synthetic-cornell-v" + std::to_string(kSyntheticGeneratorVersion) + "-seed" +
                     std::to_string(options.seed) + "-n" + std::to_string(options.count));
  if (!fs::is_directory(dir)) generate_and_publish(dir, options, progress);
  return dir;
}

fs::path default_dataset() {
  const SyntheticOptions options = default_synthetic_options();
  std::optional<ProgressLine> progress;  // only while the cache is being filled
  return synthetic_dataset(options, [&](int done) {
    if (!progress) progress.emplace("synthetic images", options.count);
    progress->update(done);
  });
}

}  // namespace vqgrasp::data
