// Private helper: opening an OpenCV FileStorage so that parse errors become FileError naming the
// file and line, and reading required keys with errors naming the key.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace vqgrasp::kinematics::detail {

/// Opens `path` for reading; FileError (with the YAML line when OpenCV reports one) on failure.
cv::FileStorage open_for_reading(const std::string& path);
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
