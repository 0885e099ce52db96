// Grasp geometry: a GraspRectangle is four corners in image coordinates (x = column, y = row, as
// Cornell files list them); a Grasp is the same thing as centre, angle, opening and jaw size.
// Conventions follow GGCNN: the first edge (corner 0 -> 1) runs along the gripper's closing
// direction; its length is the opening (GGCNN's "length", what the width map holds), the second
// edge's length is the jaw (finger) size (GGCNN's "width"); the angle is atan2(-dy, dx) of the
// first edge folded into [-pi/2, pi/2), positive counter-clockwise on screen.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

namespace vqgrasp::grasp {

struct Grasp;

/// Folds an angle into [-pi/2, pi/2) (a grasp and its 180-degree turn are the same grasp).
double fold_angle(double angle);

class GraspRectangle {
 public:
  GraspRectangle() = default;
  explicit GraspRectangle(const std::array<cv::Point2d, 4>& corners) : corners_(corners) {}

  const std::array<cv::Point2d, 4>& corners() const { return corners_; }
  const cv::Point2d& corner(int i) const { return corners_[static_cast<std::size_t>(i)]; }
  /// The corners as a closed polygon (4 points, in file order).
  std::vector<cv::Point2d> polygon() const { return {corners_.begin(), corners_.end()}; }

  /// Mean of the four corners.
  cv::Point2d centre() const;
  /// GGCNN's angle of the first edge, in [-pi/2, pi/2).
  double angle() const;
  /// Length of the first edge (corner 0 -> 1): the gripper opening.
  double opening() const;
  /// Length of the second edge (corner 1 -> 2): the jaw (finger) size.
  double jaw() const;
  /// Area of the quadrilateral (shoelace formula, always >= 0).
  double area() const;
  /// Smallest axis-aligned box holding the corners.
  cv::Rect2d bounding_box() const;
  /// True when p lies inside the (convex) quadrilateral or on its boundary.
  bool contains(const cv::Point2d& p) const;

  Grasp as_grasp() const;
  /// The exact rectangle of as_grasp() with the opening cut to a third: GGCNN's
  /// compact_polygon_coords, the region where the target maps are drawn.
  GraspRectangle middle_third() const;

  /// Rotated by `angle` radians counter-clockwise on screen about `pivot`.
  GraspRectangle rotated(double angle, const cv::Point2d& pivot) const;
  /// Scaled by `factor` about `pivot`.
  GraspRectangle scaled(double factor, const cv::Point2d& pivot = {0.0, 0.0}) const;
  GraspRectangle translated(const cv::Point2d& offset) const;
  /// Each corner mapped by the 2x3 affine matrix (x' = A (x, y, 1)).
  GraspRectangle transformed(const cv::Matx23d& affine) const;

 private:
  std::array<cv::Point2d, 4> corners_{};
};

/// A grasp as centre (x, y), angle (radians, see fold_angle), opening and jaw size (pixels).
struct Grasp {
  cv::Point2d centre;
  double angle = 0.0;
  double opening = 0.0;
  double jaw = 0.0;

  /// The rectangle whose first edge has length `opening` at `angle` and second edge `jaw`,
  /// with corners in GGCNN's order (as_gr), so as_rectangle().as_grasp() gives this grasp back.
  GraspRectangle as_rectangle() const;
};

/// Mean of all corners of all rectangles (GGCNN's crop centre). Requires a non-empty list.
cv::Point2d mean_centre(const std::vector<GraspRectangle>& rectangles);

/// `rectangle` with every corner rounded to a whole pixel, half to even (as Python's round,
/// which dougsm/ggcnn's and skumra's loaders apply to Cornell's rectangles).
GraspRectangle rounded_to_pixels(const GraspRectangle& rectangle);

/// The crop centre of dougsm/ggcnn's and skumra's evaluation: the mean of the corners rounded to
/// pixels, truncated to whole pixels. A window of side S about it (data::CropTransform) starts
/// at the centre minus S / 2 rounded down, as theirs. Requires a non-empty list.
cv::Point2d rounded_corner_centre(const std::vector<GraspRectangle>& rectangles);

/// The pixels (integer column x, row y) of an image of `size` whose centres lie in `rectangle`.
std::vector<cv::Point> pixels_inside(const GraspRectangle& rectangle, const cv::Size& size);

}  // namespace vqgrasp::grasp
