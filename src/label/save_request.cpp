// Parsing and checking the labelling page's saves.
#include "vqgrasp/label/save_request.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "vqgrasp/label/refusal.hpp"

namespace vqgrasp::label {
using Json = nlohmann::json;

namespace {
[[noreturn]] void refuse(const std::string& what) {
  throw Refusal(RefusalKind::kBadRequest, what);
}

cv::Point2d parse_corner(const Json& j, const std::string& where, const cv::Size& image) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    refuse(where + ": a corner is [x, y], two numbers");
  const cv::Point2d p(j[0].get<double>(), j[1].get<double>());
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) refuse(where + ": a coordinate is not finite");
  if (p.x < -image.width || p.x > 2.0 * image.width || p.y < -image.height ||
      p.y > 2.0 * image.height)
    refuse(where + ": corner (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
           ") is far outside the " + std::to_string(image.width) + "x" +
           std::to_string(image.height) + " image");
  return p;
}

std::vector<grasp::GraspRectangle> parse_list(const Json& body, const std::string& field,
                                              const cv::Size& image) {
  if (!body.contains(field)) refuse("the field '" + field + "' is missing");
  const Json& list = body[field];
  if (!list.is_array()) refuse("'" + field + "' is not a list of rectangles");
  if (list.size() > kMaxRectangles)
    throw Refusal(RefusalKind::kTooLarge, "'" + field + "' holds " + std::to_string(list.size()) +
                                              " rectangles, more than the " +
                                              std::to_string(kMaxRectangles) + " allowed");
  std::vector<grasp::GraspRectangle> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = field + "[" + std::to_string(i) + "]";
    if (!list[i].is_array() || list[i].size() != 4)
      refuse(where + ": a rectangle is a list of four [x, y] corners");
    std::array<cv::Point2d, 4> corners;
    for (std::size_t c = 0; c < 4; ++c)
      corners[c] = parse_corner(list[i][c], where + "[" + std::to_string(c) + "]", image);
    const grasp::GraspRectangle r(corners);
    if (!(r.area() >= 1.0)) refuse(where + ": the rectangle is degenerate (area below 1 pixel)");
    out.push_back(r);
  }
  return out;
}
}  // namespace

SaveRequest parse_save_request(const std::string& body, const cv::Size& image) {
  if (body.size() > kMaxBodyBytes)
    throw Refusal(RefusalKind::kTooLarge, "the body has " + std::to_string(body.size()) +
                                              " bytes, more than the " +
                                              std::to_string(kMaxBodyBytes) + " allowed");
  Json j;
  try {
    j = Json::parse(body);
  } catch (const Json::exception& e) {  // a syntax error, or a number beyond a double's range
    refuse(std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) refuse("the body is not a JSON object");
  if (!j.contains("version") || !j["version"].is_string())
    refuse("the field 'version' (the version the page loaded, a string) is missing");
  SaveRequest out;
  out.version = j["version"].get<std::string>();
  out.positives = parse_list(j, "positives", image);
  out.negatives = parse_list(j, "negatives", image);
  return out;
}

}  // namespace vqgrasp::label
