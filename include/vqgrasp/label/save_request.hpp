// What a save of the labelling page carries, and its validation: a JSON object
//   {"version": "<the version loaded>", "positives": [R, ...], "negatives": [R, ...]}
// where each rectangle R is four [x, y] corners in image pixels (x = column, y = row), the first
// edge along the gripper's opening as in Cornell's files. Anything else is refused with a message
// that names the field at fault: malformed JSON, a missing or mistyped field, a corner that is not
// two finite numbers or lies far outside the image, a degenerate rectangle, too many rectangles
// or too large a body.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::label {

/// The largest body a save may have, and the most rectangles one list may hold.
inline constexpr std::size_t kMaxBodyBytes = 1 << 20;
inline constexpr std::size_t kMaxRectangles = 1000;

struct SaveRequest {
  std::string version;
  std::vector<grasp::GraspRectangle> positives;
  std::vector<grasp::GraspRectangle> negatives;
};

/// Parses and checks a save for an image of `image` size: every corner must lie within the image
/// grown by its own size on every side, and every rectangle must cover at least one square pixel.
/// Refusal kBadRequest or kTooLarge with what is wrong.
SaveRequest parse_save_request(const std::string& body, const cv::Size& image);

}  // namespace vqgrasp::label
