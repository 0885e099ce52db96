// OpenCV FileStorage access with vqgrasp's file errors.
#include "file_storage.hpp"

#include <filesystem>
#include <regex>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics::detail {

cv::FileStorage open_for_reading(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw FileError(path, "no such file");
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw FileError(path, "cannot open for reading");
    return fs;
  } catch (const cv::Exception& e) {
    // OpenCV names the place in e.func as "file(line): message".
    std::smatch match;
    const std::string where = e.func;
    if (std::regex_search(where, match, std::regex(R"(\((\d+)\): (.*)$)")))
      throw FileError(path, "YAML error: " + match[2].str(), std::stol(match[1].str()));
    throw FileError(path, "YAML error: " + e.msg);
  }
}

cv::FileStorage open_for_writing(const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw FileError(path, "cannot open for writing");
  return fs;
}

cv::FileNode required(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) throw FileError(path, "missing key '" + key + "'");
  return node;
}

double required_real(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = required(fs, path, key);
  if (!node.isReal() && !node.isInt()) throw FileError(path, "key '" + key + "' is not a number");
  return node.real();
}

cv::Mat required_matrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                        int rows, int cols) {
  cv::Mat m;
  try {
    required(fs, path, key) >> m;
  } catch (const cv::Exception& e) {
    throw FileError(path, "key '" + key + "' is not an opencv-matrix: " + e.msg);
  }
  if (m.empty()) throw FileError(path, "key '" + key + "' is not an opencv-matrix");
  if ((rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols))
    throw FileError(path, "key '" + key + "' is " + std::to_string(m.rows) + "x" +
                              std::to_string(m.cols) + ", expected " + std::to_string(rows) + "x" +
                              std::to_string(cols));
  cv::Mat out;
  m.convertTo(out, CV_64F);
  return out;
}

}  // namespace vqgrasp::kinematics::detail
