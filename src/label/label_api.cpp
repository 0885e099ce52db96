// Routing and answering the labelling page's requests.
#include "vqgrasp/label/label_api.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "vqgrasp/label/label_order.hpp"
#include "vqgrasp/label/refusal.hpp"
#include "vqgrasp/label/save_request.hpp"

namespace vqgrasp::label {
using Json = nlohmann::json;

namespace {
constexpr char kMeasure[] =
    "the height of the highest peak of the network's Q map (lowest first: least sure)";

Json rectangles_json(const std::vector<grasp::GraspRectangle>& rectangles) {
  Json out = Json::array();
  for (const grasp::GraspRectangle& r : rectangles) {
    Json corners = Json::array();
    for (int c = 0; c < 4; ++c) corners.push_back({r.corner(c).x, r.corner(c).y});
    out.push_back(corners);
  }
  return out;
}

// Invalid UTF-8 (a name or message quoting a request's bytes) is replaced, never thrown.
Response json_response(const Json& j, int status = 200) {
  return {status, "application/json", j.dump(-1, ' ', false, Json::error_handler_t::replace)};
}

std::uint64_t parse_seed(const std::map<std::string, std::string>& query) {
  const auto it = query.find("seed");
  if (it == query.end()) return 0;
  static const std::regex digits(R"(\d{1,18})");
  if (!std::regex_match(it->second, digits))
    throw Refusal(RefusalKind::kBadRequest, "seed '" + it->second.substr(0, 40) +
                                                "' is not a whole number of 1 to 18 digits");
  return std::stoull(it->second);
}

// The printable start of a text for a log line or message.
std::string shown(const std::string& text) {
  std::string out = text.substr(0, 120);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return text.size() > 120 ? out + "..." : out;
}
}  // namespace

LabelApi::LabelApi(LabelStore& store, const Proposer* proposer, Page page, Log log)
    : store_(store), proposer_(proposer), page_(std::move(page)), log_(std::move(log)) {}

Response LabelApi::handle(const Request& request) const {
  Response response;
  std::string what;
  try {
    response = route(request);
  } catch (const Refusal& e) {
    response = json_response({{"error", e.what()}}, e.status());
    what = e.what();
  } catch (const std::exception& e) {
    response = json_response({{"error", e.what()}}, 500);
    what = e.what();
  }
  if (response.status >= 400 && log_)
    log_("refused " + shown(request.method) + " " + shown(request.path) + ": " +
         std::to_string(response.status) + " " + what);
  return response;
}

Response LabelApi::route(const Request& request) const {
  const std::string& path = request.path;
  if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos ||
      path.find('\0') != std::string::npos)
    throw Refusal(RefusalKind::kBadRequest,
                  "the path '" + shown(path) + "' climbs out of the page (.., \\ or NUL)");
  const bool get = request.method == "GET";
  if (const auto file = page_.find(path); file != page_.end()) {
    if (!get) throw Refusal(RefusalKind::kNotAllowed, path + " takes GET only");
    return {200, file->second.content_type, file->second.bytes};
  }
  if (path == "/api/info") {
    if (!get) throw Refusal(RefusalKind::kNotAllowed, path + " takes GET only");
    return json_response({{"folder", store_.folder().string()},
                          {"images", store_.images().size()},
                          {"proposals", proposer_ != nullptr},
                          {"measure", kMeasure}});
  }
  if (path == "/api/images") {
    if (!get) throw Refusal(RefusalKind::kNotAllowed, path + " takes GET only");
    return list(request);
  }
  static const std::regex image_path(R"(/api/images/([^/]*)(/(image|depth|proposals|labels))?)");
  std::smatch m;
  if (!std::regex_match(path, m, image_path))
    throw Refusal(RefusalKind::kNotFound, "nothing is served at '" + shown(path) + "'");
  const std::string name = m[1];
  static const std::regex name_pattern(R"(pcd\d{1,8})");
  if (!std::regex_match(name, name_pattern))
    throw Refusal(RefusalKind::kBadRequest,
                  "'" + shown(name) + "' is no image name (pcd followed by digits)");
  const std::string part = m[3];
  if (part == "labels") {
    if (request.method != "PUT") throw Refusal(RefusalKind::kNotAllowed, path + " takes PUT only");
    return save(name, request.body);
  }
  if (!get) throw Refusal(RefusalKind::kNotAllowed, path + " takes GET only");
  if (part.empty()) return image_labels(name);
  if (part == "image") return {200, "image/png", store_.image_bytes(name)};
  if (part == "depth") return depth(name);
  return proposals(name);
}

Response LabelApi::list(const Request& request) const {
  const auto order_it = request.query.find("order");
  const LabelOrder order =
      parse_label_order(order_it == request.query.end() ? "folder" : order_it->second);
  const std::uint64_t seed = parse_seed(request.query);
  if (order == LabelOrder::kUncertainty && proposer_ == nullptr)
    throw Refusal(RefusalKind::kBadRequest,
                  "the uncertainty order needs a network: start vqgrasp_label with --checkpoint");
  const std::vector<data::Sample>& images = store_.images();
  std::vector<ImageLabels> labels;
  std::vector<bool> labelled;
  std::vector<double> peaks(images.size(), 0.0);
  for (std::size_t i = 0; i < images.size(); ++i) {
    labels.push_back(store_.labels(images[i].name));
    labelled.push_back(labels.back().labelled);
    if (order == LabelOrder::kUncertainty && !labelled.back())
      peaks[i] = proposer_->propose(store_, images[i].name).peak;
  }
  Json list = Json::array();
  for (const std::size_t i : label_order(labelled, peaks, order, seed)) {
    Json entry = {{"name", images[i].name},
                  {"folder", images[i].folder},
                  {"labelled", labelled[i]},
                  {"positives", labels[i].positives.size()},
                  {"negatives", labels[i].negatives.size()},
                  {"has_depth", store_.has_depth(images[i].name)}};
    if (order == LabelOrder::kUncertainty && !labelled[i] && !std::isnan(peaks[i]))
      entry["peak"] = peaks[i];
    list.push_back(entry);
  }
  return json_response({{"order", to_string(order)}, {"measure", kMeasure}, {"images", list}});
}

Response LabelApi::image_labels(const std::string& name) const {
  const ImageLabels labels = store_.labels(name);
  const cv::Size size = store_.image_size(name);
  return json_response({{"name", name},
                        {"width", size.width},
                        {"height", size.height},
                        {"has_depth", store_.has_depth(name)},
                        {"labelled", labels.labelled},
                        {"version", labels.version},
                        {"dropped_nan", labels.dropped_nan},
                        {"positives", rectangles_json(labels.positives)},
                        {"negatives", rectangles_json(labels.negatives)}});
}

Response LabelApi::save(const std::string& name, const std::string& body) const {
  const SaveRequest request = parse_save_request(body, store_.image_size(name));
  const std::string version =
      store_.save(name, request.positives, request.negatives, request.version);
  if (log_)
    log_("saved " + name + ": " + std::to_string(request.positives.size()) + " positive, " +
         std::to_string(request.negatives.size()) + " negative");
  return json_response({{"version", version}});
}

Response LabelApi::proposals(const std::string& name) const {
  store_.image(name);  // an unknown name is refused before "no checkpoint"
  if (proposer_ == nullptr)
    throw Refusal(RefusalKind::kNotFound, "no proposals: vqgrasp_label runs without --checkpoint");
  const ImageProposals p = proposer_->propose(store_, name);
  Json grasps = Json::array();
  for (const Proposal& g : p.grasps)
    grasps.push_back({{"corners", rectangles_json({g.rectangle})[0]}, {"quality", g.quality}});
  Json out = {{"name", name}, {"grasps", grasps}};
  if (p.unavailable.empty())
    out["peak"] = p.peak;
  else
    out["unavailable"] = p.unavailable;
  return json_response(out);
}

Response LabelApi::depth(const std::string& name) const {
  const cv::Mat metres = store_.depth(name);
  double low = 0, high = 0;
  cv::minMaxLoc(metres, &low, &high);
  cv::Mat grey;
  // Near is bright: the objects on the table stand out from it.
  metres.convertTo(grey, CV_8U, high > low ? -255.0 / (high - low) : 0.0,
                   high > low ? 255.0 * high / (high - low) : 128.0);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", grey, png))
    throw FileError(store_.image(name).name, "cannot encode the depth image");
  return {200, "image/png", std::string(png.begin(), png.end())};
}

}  // namespace vqgrasp::label
