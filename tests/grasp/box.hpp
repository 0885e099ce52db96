// The axis-aligned grasp rectangle from (x0, y0) to (x1, y1), first edge along x, for tests.
#pragma once

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::grasp::test {

inline GraspRectangle box(double x0, double y0, double x1, double y1) {
  return GraspRectangle(
      {cv::Point2d(x0, y0), cv::Point2d(x1, y0), cv::Point2d(x1, y1), cv::Point2d(x0, y1)});
}

}  // namespace vqgrasp::grasp::test
