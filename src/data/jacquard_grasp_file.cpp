// Reading and writing Jacquard grasp files, and the map between their lines and rectangles.
#include "vqgrasp/data/jacquard_grasp_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "text_lines.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {
constexpr const char* kFields[] = {"x", "y", "theta", "w", "h"};

// The ';'-separated fields of a line, each without surrounding blanks.
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(';', start);
    std::string_view field = line.substr(start, end == std::string_view::npos ? end : end - start);
    const std::vector<std::string_view> tokens = detail::split_tokens(field);
    fields.push_back(tokens.size() == 1 ? tokens[0] : field);
    if (end == std::string_view::npos) return fields;
    start = end + 1;
  }
}
}  // namespace

grasp::GraspRectangle to_rectangle(const JacquardGrasp& g) {
  return grasp::Grasp{{g.x, g.y}, grasp::fold_angle(-deg_to_rad(g.theta)), g.w, g.h}.as_rectangle();
}

JacquardGrasp to_jacquard_grasp(const grasp::GraspRectangle& rectangle) {
  const grasp::Grasp g = rectangle.as_grasp();
  return {g.centre.x, g.centre.y, -rad_to_deg(g.angle), g.opening, g.jaw};
}

JacquardGraspFile read_jacquard_grasp_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string text = detail::read_text_file(path);
  JacquardGraspFile out;
  const std::vector<std::string_view> lines = detail::split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const long line_no = static_cast<long>(i) + 1;
    if (detail::split_tokens(lines[i]).empty()) continue;
    const std::vector<std::string_view> fields = split_fields(lines[i]);
    if (fields.size() != 5)
      throw FileError(name,
                      "expected five numbers \"x;y;theta;w;h\", found " +
                          std::to_string(fields.size()) + " fields",
                      line_no);
    double v[5];
    bool has_nan = false;
    for (std::size_t k = 0; k < 5; ++k) {
      if (!detail::parse_number(fields[k], v[k]) || std::isinf(v[k]))
        throw FileError(
            name, std::string(kFields[k]) + " is not a number: \"" + std::string(fields[k]) + "\"",
            line_no);
      has_nan = has_nan || std::isnan(v[k]);
    }
    if (has_nan) {
      ++out.dropped_nan;
      continue;
    }
    for (std::size_t k = 3; k < 5; ++k)
      if (!(v[k] > 0))
        throw FileError(name,
                        std::string(kFields[k]) + " must be a positive size in pixels, found " +
                            std::string(fields[k]),
                        line_no);
    out.rectangles.push_back(to_rectangle({v[0], v[1], v[2], v[3], v[4]}));
  }
  return out;
}

std::string jacquard_line(const JacquardGrasp& g) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%.10g;%.10g;%.10g;%.10g;%.10g", g.x, g.y, g.theta, g.w,
                g.h);
  return buffer;
}

void write_jacquard_grasp_file(const std::filesystem::path& path,
                               const std::vector<grasp::GraspRectangle>& rectangles) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FileError(path.string(), "cannot write file");
  for (const grasp::GraspRectangle& r : rectangles)
    out << jacquard_line(to_jacquard_grasp(r)) << "\r\n";
  if (!out) throw FileError(path.string(), "cannot write file");
}

}  // namespace vqgrasp::data
