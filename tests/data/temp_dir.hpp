// A fresh temporary folder for one test, removed with everything in it at the end of the scope;
// the shared data folders; a small image writer for fake datasets.
#pragma once

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>
#include <string>

namespace vqgrasp::data::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("vqgrasp-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

  /// Writes `text` byte for byte to path()/relative (creating folders) and returns its path.
  std::filesystem::path write(const std::string& relative, const std::string& text) const {
    const std::filesystem::path p = path_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// Writes a flat-colour 8-bit BGR PNG of `size` to `path`, creating its folders.
inline void write_flat_png(const std::filesystem::path& path, cv::Size size) {
  std::filesystem::create_directories(path.parent_path());
  if (!cv::imwrite(path.string(), cv::Mat(size, CV_8UC3, cv::Scalar(10, 20, 30))))
    throw std::runtime_error("cannot write " + path.string());
}

/// The shared real samples, or "" when the configured folder is absent.
inline std::filesystem::path shared_cornell_dir() {
  const std::filesystem::path dir = std::filesystem::path(VQG_SHARED_DATA_DIR) / "cornell";
  return std::filesystem::is_directory(dir / "01") ? dir : std::filesystem::path();
}

/// The shared real Jacquard samples, or "" when the configured folder is absent.
inline std::filesystem::path shared_jacquard_dir() {
  const std::filesystem::path dir = std::filesystem::path(VQG_SHARED_DATA_DIR) / "jacquard_samples";
  return std::filesystem::is_directory(dir) ? dir : std::filesystem::path();
}

}  // namespace vqgrasp::data::testing
