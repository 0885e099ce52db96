// OpenCV FileStorage access with vqgrasp's file errors.
#include "file_storage.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core/utils/logger.hpp>
#include <regex>
#include <sstream>

#include "opencv_probe.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics::detail {
namespace {
// OpenCV's multi-line message as one line, for an error that names the file.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string node_text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}
// Two classes of malformed YAML that OpenCV 4.6's reader cannot survive, both found by the
// fuzzers and refused here (naming the line) before OpenCV reads the file; no valid file has
// either:
// - an empty key with blanks before it, in a block map ("a:\n  b: 1\n  : 2") or a flow map
//   ("{ a: 1, : 2 }"): std::terminate on a std::length_error from its key parser (fuzz_mapping);
// - a bare scalar line in block context (" n: d\npe\n- n": neither "key: value" nor "- item"
//   nor inside [...] or {...}): an endless loop (fuzz_camera).
// A NUL byte, which no text file holds, is refused too (fuzz_mapping's second finding had many).
void refuse_what_opencv_cannot_read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.rfind("%YAML", 0) != 0) return;  // XML and JSON go to other readers
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw FileError(path, "holds a NUL byte: not a text file",
                    1 + static_cast<long>(std::count(text.begin(), text.begin() + nul, '\n')));
  long line = 1;
  int flow_depth = 0, flow_depth_at_line_start = 0;
  char quote = 0;
  char key_may_start = '\n';  // the last character after which a key may begin, or 0
  bool line_has_colon = false;
  std::size_t line_start = 0;
  const auto check_line_end = [&](std::size_t end) {
    std::size_t first = text.find_first_not_of(" \t", line_start);
    if (line > 1 && flow_depth_at_line_start == 0 && first < end && !line_has_colon &&
        std::string("#-.%").find(text[first]) == std::string::npos)
      throw FileError(path, "neither \"key: value\" nor \"- item\"", line);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;  // a comment
      continue;
    } else if (c == '[' || c == '{') {
      ++flow_depth;
    } else if ((c == ']' || c == '}') && flow_depth > 0) {
      --flow_depth;
    } else if (c == ':') {
      if (key_may_start != 0 && i > 0 && text[i - 1] == ' ')
        throw FileError(path, "an empty key", line);
      line_has_colon = true;
    }
    if (c == '\n') {
      check_line_end(i);
      ++line;
      line_start = i + 1;
      flow_depth_at_line_start = flow_depth;
      line_has_colon = false;
      quote = 0;
    }
    if (c == '\n' || c == '{' || c == ',')
      key_may_start = c;
    else if (c != ' ')
      key_may_start = 0;
  }
  check_line_end(text.size());
}

}  // namespace

cv::FileStorage open_for_reading(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw FileError(path, "no such file");
  if (std::filesystem::file_size(path) == 0) throw FileError(path, "empty file");
  refuse_what_opencv_cannot_read(path);
  // The fuzzers found more inputs on which OpenCV 4.6's reader hangs or aborts than the two
  // classes above (bug 20), so OpenCV reads every file in a helper process first.
  probe_with_opencv(path);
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
    throw FileError(path, "YAML error: " + one_line(e.msg));
  }
}

cv::FileStorage open_for_writing(const std::string& path) {
  // OpenCV would log its own line about a file it cannot open; the FileError below says it once.
  const cv::utils::logging::LogLevel level =
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  cv::utils::logging::setLogLevel(level);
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
