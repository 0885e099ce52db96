// OpenCV FileStorage access with vqgrasp's file errors.
#include "file_storage.hpp"

#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics::detail {
namespace {
std::string node_text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}
}  // namespace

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
  const double value = node.real();
  if (!std::isfinite(value)) throw FileError(path, "key '" + key + "' is not a finite number");
  return value;
}

int required_integer(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                     int low, int high) {
  const double value = required_real(fs, path, key);
  if (value != std::floor(value) || value < low || value > high)
    throw FileError(path, "key '" + key + "' must be an integer in " + std::to_string(low) + ".." +
                              std::to_string(high) + ", not " + node_text(value));
  return static_cast<int>(value);
}

cv::Mat required_matrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                        int rows, int cols) {
  const cv::FileNode node = required(fs, path, key);
  // OpenCV allocates rows x cols as the file says before it reads the data: found by fuzz_camera,
  // a 200-byte file made it ask for 80 GB. The size must not exceed the data values given.
  if (!node.isMap() || !node["rows"].isInt() || !node["cols"].isInt() || !node["data"].isSeq())
    throw FileError(path, "key '" + key + "' is not an opencv-matrix");
  const cv::FileNode data = node["data"];
  const int declared_rows = node["rows"], declared_cols = node["cols"];
  if (declared_rows < 0 || declared_cols < 0 ||
      static_cast<long long>(declared_rows) * declared_cols > static_cast<long long>(data.size()))
    throw FileError(path, "key '" + key + "' declares " + std::to_string(declared_rows) + "x" +
                              std::to_string(declared_cols) + " values but holds " +
                              std::to_string(data.size()));
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    throw FileError(path, "key '" + key + "' is not an opencv-matrix: " + e.msg);
  }
  if (m.empty()) throw FileError(path, "key '" + key + "' is not an opencv-matrix");
  if (m.channels() != 1)
    throw FileError(
        path, "key '" + key + "' has " + std::to_string(m.channels()) + " channels, expected 1");
  if ((rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols))
    throw FileError(path, "key '" + key + "' is " + std::to_string(m.rows) + "x" +
                              std::to_string(m.cols) + ", expected " + std::to_string(rows) + "x" +
                              std::to_string(cols));
  cv::Mat out;
  m.convertTo(out, CV_64F);
  if (!cv::checkRange(out))
    throw FileError(path, "key '" + key + "' holds a NaN or infinite value");
  return out;
}

}  // namespace vqgrasp::kinematics::detail
