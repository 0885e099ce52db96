// Cornell rectangle files (pcdNNNNcpos.txt, pcdNNNNcneg.txt): four lines "x y" per rectangle
// (x = column, y = row), CRLF or LF (mixed even within a file), trailing spaces, integers or
// floats. A rectangle with a NaN vertex is dropped whole and counted; an empty file is valid.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::data {

struct RectangleFile {
  std::vector<grasp::GraspRectangle> rectangles;
  int dropped_nan = 0;  ///< rectangles left out because a vertex was NaN
};

/// Reads a rectangle file. Blank lines are skipped. Throws FileError naming the file and line for
/// a line that is not two numbers (or holds an infinity) and for a count of coordinate lines that
/// is not a multiple of 4 (naming the first line of the unfinished rectangle).
RectangleFile read_rectangle_file(const std::filesystem::path& path);

/// The text of a rectangle file in the format Cornell ships (what write_rectangle_file writes).
std::string format_rectangle_file(const std::vector<grasp::GraspRectangle>& rectangles);

/// Writes rectangles in the format Cornell ships: "x y " lines (the fourth of each rectangle
/// without the trailing space), CRLF line endings, at most three decimals.
void write_rectangle_file(const std::filesystem::path& path,
                          const std::vector<grasp::GraspRectangle>& rectangles);

}  // namespace vqgrasp::data
