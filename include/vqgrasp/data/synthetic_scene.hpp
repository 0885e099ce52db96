// One synthetic Cornell-style scene, 640x480: a light, slightly textured board under varied
// lighting with one or more objects (boxes, cylinders seen from above, L and T shapes, mugs with
// handles, tools) of varied colour, size and pose. Positive rectangles are where a parallel gripper
// closes across an object with both fingers on free board, laid over all of each part it can take
// (a bar tiled a jaw apart, a disk at three angles, a rim at six places; at most 16 a scene), as a
// careful labeller would mark them; negative ones are where it cannot (a finger lands on the
// object: too wide, or along the long axis of a box; or nothing between the fingers: off the
// object). Deterministic in (seed, index).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::data {

/// Images of the same object id show the same main object (shape, size, colour) in new poses,
/// under new light and with other companions, so object-wise splits mean something.
inline constexpr int kSyntheticImagesPerObject = 4;

struct SyntheticScene {
  cv::Mat image;  ///< CV_8UC3, B, G, R (as written to r.png)
  cv::Mat depth;  ///< CV_32FC1, metres from the camera
  std::vector<grasp::GraspRectangle> positives;
  std::vector<grasp::GraspRectangle> negatives;
  int object_id = 0;        ///< index / kSyntheticImagesPerObject
  std::string object_kind;  ///< "box", "cylinder", "l_shape", "t_shape", "mug" or "tool"
};

SyntheticScene render_synthetic_scene(std::uint64_t seed, int index);

}  // namespace vqgrasp::data
