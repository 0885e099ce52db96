// Detected grasps as people and programs read them: one line of text per grasp, or a JSON array
// of {center [x, y], angle (radians), angle_deg, opening, jaw, quality, corners [[x, y] x 4]}.
#pragma once

#include <string>
#include <vector>

#include "vqgrasp/grasp/detect.hpp"

namespace vqgrasp::grasp {

/// "1: centre (312.0, 244.0) angle 12.3 deg opening 48.2 jaw 24.1 quality 0.873 corners (x, y)
/// (x, y) (x, y) (x, y)" lines.
std::string grasps_text(const std::vector<DetectedGrasp>& grasps);

/// A JSON array, compact.
std::string grasps_json(const std::vector<DetectedGrasp>& grasps);

/// The rectangles of the grasps, in order.
std::vector<GraspRectangle> rectangles_of(const std::vector<DetectedGrasp>& grasps);

}  // namespace vqgrasp::grasp
