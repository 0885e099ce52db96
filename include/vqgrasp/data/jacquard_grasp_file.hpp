// Jacquard grasp files (<n>_<object>_grasps.txt): one grasp a line, "x;y;theta;w;h" (CRLF or LF):
// centre x (column) and y (row) in pixels, theta in degrees, w the gripper opening along the
// grasp axis, h the jaw size. The same x;y;theta;w often repeats with several h; every line is
// one rectangle, duplicates kept.
//
// Convention (image y down): theta is measured clockwise on screen, from the image's +x axis
// towards +y, so the library's angle (counter-clockwise on screen, atan2(-dy, dx)) is -theta in
// radians; dougsm/ggcnn reads the files the same way (Grasp(centre, -theta, w, h)). The
// rectangle's first edge (corner 0 -> 1) has length w, its second edge length h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::data {

/// One line of a grasp file, in the file's own terms.
struct JacquardGrasp {
  double x = 0, y = 0;  ///< centre, pixels (x = column, y = row)
  double theta = 0;     ///< degrees, clockwise on screen
  double w = 0;         ///< gripper opening, pixels
  double h = 0;         ///< jaw size, pixels
};

grasp::GraspRectangle to_rectangle(const JacquardGrasp& grasp);
/// The line's values of a rectangle (theta in (-90, 90], see the convention above).
JacquardGrasp to_jacquard_grasp(const grasp::GraspRectangle& rectangle);

struct JacquardGraspFile {
  std::vector<grasp::GraspRectangle> rectangles;
  int dropped_nan = 0;  ///< lines left out because a value was NaN
};

/// Reads a grasp file. Blank lines are skipped; a line with a NaN value is dropped and counted.
/// FileError naming the file and line for a line that is not five numbers separated by ';', for
/// an infinity, and for an opening or jaw size that is not positive.
JacquardGraspFile read_jacquard_grasp_file(const std::filesystem::path& path);

/// "x;y;theta;w;h", each value with up to ten significant digits.
std::string jacquard_line(const JacquardGrasp& grasp);

/// Writes rectangles as a grasp file, CRLF line endings as the dataset ships.
void write_jacquard_grasp_file(const std::filesystem::path& path,
                               const std::vector<grasp::GraspRectangle>& rectangles);

}  // namespace vqgrasp::data
