// Text and JSON forms of detected grasps.
#include "vqgrasp/grasp/grasp_report.hpp"
#include "vqgrasp/support/units.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace vqgrasp::grasp {
std::string grasps_text(const std::vector<DetectedGrasp>& grasps) {
  std::string text;
  char part[200];
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const Grasp& g = grasps[i].grasp;
    std::snprintf(part, sizeof part,
                  "%zu: centre (%.1f, %.1f) angle %.1f deg opening %.1f jaw %.1f quality %.3f "
                  "corners",
                  i + 1, g.centre.x, g.centre.y, rad_to_deg(g.angle), g.opening, g.jaw,
                  grasps[i].quality);
    text += part;
    const GraspRectangle rectangle = g.as_rectangle();
    for (const cv::Point2d& c : rectangle.corners()) {
      std::snprintf(part, sizeof part, " (%.1f, %.1f)", c.x, c.y);
      text += part;
    }
    text += "\n";
  }
  return text;
}

std::string grasps_json(const std::vector<DetectedGrasp>& grasps) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const DetectedGrasp& d : grasps) {
    const Grasp& g = d.grasp;
    nlohmann::ordered_json corners = nlohmann::ordered_json::array();
    const GraspRectangle rectangle = g.as_rectangle();
    for (const cv::Point2d& c : rectangle.corners()) corners.push_back({c.x, c.y});
    out.push_back({{"center", {g.centre.x, g.centre.y}},
                   {"angle", g.angle},
                   {"angle_deg", rad_to_deg(g.angle)},
                   {"opening", g.opening},
                   {"jaw", g.jaw},
                   {"quality", d.quality},
                   {"corners", corners}});
  }
  return out.dump();
}

std::vector<GraspRectangle> rectangles_of(const std::vector<DetectedGrasp>& grasps) {
  std::vector<GraspRectangle> out;
  for (const DetectedGrasp& d : grasps) out.push_back(d.grasp.as_rectangle());
  return out;
}

}  // namespace vqgrasp::grasp
