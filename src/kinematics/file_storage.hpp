// Private helper: opening an OpenCV FileStorage so that parse errors become FileError naming the
// file and line, and reading required keys with errors naming the key.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics::detail {

/// Opens `path` for reading; FileError (with the YAML line when OpenCV reports one) on failure.
cv::FileStorage open_for_reading(const std::string& path);
/// Runs `read` (which reads `path` through FileStorage), turning OpenCV's own errors into a
/// FileError naming the file: found by fuzz_camera, looking a key up in a document that is not a
/// map (a sequence, a scalar, a second document) is an OpenCV assertion, not a file error.
template <typename Read>
auto with_file_errors(const std::string& path, Read&& read) {
  try {
    return read();
  } catch (const cv::Exception& e) {
    throw FileError(path, "not a file of the expected form: " + e.msg);
  }
}

/// Opens `path` for writing; FileError on failure.
cv::FileStorage open_for_writing(const std::string& path);

/// The node `key` at the top level; FileError naming path and key when it is absent.
cv::FileNode required(const cv::FileStorage& fs, const std::string& path, const std::string& key);
/// A finite number.
double required_real(const cv::FileStorage& fs, const std::string& path, const std::string& key);
/// A whole number in [low, high].
int required_integer(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                     int low, int high);
/// A single-channel matrix node of the given size (any size when rows/cols is 0) of finite
/// values, as doubles.
cv::Mat required_matrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                        int rows, int cols);

}  // namespace vqgrasp::kinematics::detail
