// Intersection over union of two grasp rectangles: exactly, by clipping one convex polygon with
// the other, or rasterised as GGCNN does it (counting the pixels whose centres fall inside each
// rectangle). See docs/evaluation.md for where the two differ.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::grasp {

enum class IouMethod { kExact, kRasterised };

/// Signed area of a polygon (shoelace; positive when the vertices run counter-clockwise in a
/// y-up frame, i.e. clockwise on screen).
double signed_area(const std::vector<cv::Point2d>& polygon);

/// The part of convex polygon `subject` inside convex polygon `clip` (Sutherland-Hodgman).
/// Either orientation is accepted. Empty when they do not overlap.
std::vector<cv::Point2d> clip_convex(const std::vector<cv::Point2d>& subject,
                                     const std::vector<cv::Point2d>& clip);

/// Exact IoU of the two (convex) rectangles; 0 when the union has no area.
double iou_exact(const GraspRectangle& a, const GraspRectangle& b);

/// GGCNN's IoU: pixels (integer x, y) whose centres lie in each rectangle, intersection count
/// over union count; 0 when neither covers a pixel. Pixels at negative coordinates count too
/// (GGCNN's numpy indexing would wrap them around instead).
double iou_rasterised(const GraspRectangle& a, const GraspRectangle& b);

double iou(const GraspRectangle& a, const GraspRectangle& b, IouMethod method);

}  // namespace vqgrasp::grasp
