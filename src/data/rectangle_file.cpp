// Reading and writing Cornell rectangle files.
#include "vqgrasp/data/rectangle_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "text_lines.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
// Far beyond any image, yet small enough that the pixel arithmetic downstream stays exact in int.
constexpr double kLargestCoordinate = 1e6;

// "12.5", "300", "286.999": up to three decimals without trailing zeros.
std::string format_coordinate(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  std::string s(buffer);
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}
}  // namespace

RectangleFile read_rectangle_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string text = detail::read_text_file(path);
  RectangleFile out;
  std::array<cv::Point2d, 4> corners;
  bool has_nan = false;
  int filled = 0;
  long first_line = 0;
  const std::vector<std::string_view> lines = detail::split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const long line_no = static_cast<long>(i) + 1;
    const std::vector<std::string_view> tokens = detail::split_tokens(lines[i]);
    if (tokens.empty()) continue;
    if (tokens.size() != 2)
      throw FileError(
          name, "expected two numbers \"x y\", found " + std::to_string(tokens.size()) + " tokens",
          line_no);
    double xy[2];
    for (int k = 0; k < 2; ++k) {
      if (!detail::parse_number(tokens[static_cast<std::size_t>(k)], xy[k]) || std::isinf(xy[k]))
        throw FileError(
            name, "not a number: \"" + std::string(tokens[static_cast<std::size_t>(k)]) + "\"",
            line_no);
      if (std::abs(xy[k]) > kLargestCoordinate)
        throw FileError(name,
                        "coordinate " + std::string(tokens[static_cast<std::size_t>(k)]) +
                            " is no pixel position (beyond +-1e6)",
                        line_no);
    }
    if (filled == 0) first_line = line_no;
    has_nan = has_nan || std::isnan(xy[0]) || std::isnan(xy[1]);
    corners[static_cast<std::size_t>(filled++)] = {xy[0], xy[1]};
    if (filled == 4) {
      if (has_nan)
        ++out.dropped_nan;
      else
        out.rectangles.emplace_back(corners);
      filled = 0;
      has_nan = false;
    }
  }
  if (filled != 0)
    throw FileError(name,
                    "rectangle started here has " + std::to_string(filled) +
                        " of 4 corner lines (the number of coordinate lines must be a multiple "
                        "of 4)",
                    first_line);
  return out;
}

std::string format_rectangle_file(const std::vector<grasp::GraspRectangle>& rectangles) {
  std::string text;
  for (const grasp::GraspRectangle& r : rectangles)
    for (int i = 0; i < 4; ++i)
      text += format_coordinate(r.corner(i).x) + ' ' + format_coordinate(r.corner(i).y) +
              (i < 3 ? " \r\n" : "\r\n");
  return text;
}

void write_rectangle_file(const std::filesystem::path& path,
                          const std::vector<grasp::GraspRectangle>& rectangles) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FileError(path.string(), "cannot write file");
  out << format_rectangle_file(rectangles);
  if (!out) throw FileError(path.string(), "cannot write file");
}

}  // namespace vqgrasp::data
