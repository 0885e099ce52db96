// The labelling tool's HTTP API end to end: a LabelServer on an ephemeral loopback port over a
// folder made by the import, driven by cpp-httplib's client: list, load, save (read back by the
// Cornell reader), two tabs' conflict, proposals and the uncertainty order against the detector
// itself, and every refusal of docs/labelling.md's safety list, each answered with its status and
// a message and logged, with the files untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "label_folder.hpp"
#include "support/scratch_folder.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/label/label_server.hpp"
#include "vqgrasp/label/save_request.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"

// After Eigen (through the library's headers): clang 14 cannot parse Eigen's products after
// what httplib.h brings in.
#include <httplib.h>

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kCheckpoint = fs::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Json rectangle_json(const grasp::GraspRectangle& r) {
  Json corners = Json::array();
  for (int c = 0; c < 4; ++c) corners.push_back({r.corner(c).x, r.corner(c).y});
  return corners;
}

class LabelHttp : public ::testing::Test {
 protected:
  void SetUp() override { start(false); }
  void TearDown() override { stop(); }

  void start(bool with_proposals) {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = testing::process_scratch_folder() / test->name();
    fs::remove_all(root_);
    folder_ = root_ / "cornell";
    testing::make_label_folder(root_ / "plain", folder_);
    store_ = std::make_unique<label::LabelStore>(folder_);
    if (with_proposals) proposer_ = std::make_unique<label::Proposer>(kCheckpoint, 3);
    label::Page page{{"/", {"text/html", "<p>page</p>"}}};
    api_ = std::make_unique<label::LabelApi>(*store_, proposer_.get(), page,
                                             [this](const std::string& line) {
                                               const std::lock_guard<std::mutex> lock(mutex_);
                                               log_.push_back(line);
                                             });
    server_ = std::make_unique<label::LabelServer>(*api_);
    port_ = server_->bind("127.0.0.1", 0);
    thread_ = std::thread([this] { server_->run(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }
  void stop() {
    if (!server_) return;
    server_->stop();
    thread_.join();
    server_.reset();
    proposer_.reset();
  }
  void restart_with_proposals() {
    stop();
    start(true);
  }

  // The answer's status and JSON body.
  std::pair<int, Json> get(const std::string& path) {
    const httplib::Result r = client_->Get(path.c_str());
    EXPECT_TRUE(r) << path;
    if (!r) return {0, {}};
    return {r->status, r->get_header_value("Content-Type") == "application/json"
                           ? Json::parse(r->body)
                           : Json(r->body)};
  }
  std::pair<int, Json> put(const std::string& name, const std::string& body) {
    const httplib::Result r =
        client_->Put(("/api/images/" + name + "/labels").c_str(), body, "application/json");
    EXPECT_TRUE(r);
    if (!r) return {0, {}};
    return {r->status, Json::parse(r->body)};
  }
  static std::string save_body(const std::string& version,
                               const std::vector<grasp::GraspRectangle>& positives,
                               const std::vector<grasp::GraspRectangle>& negatives = {}) {
    Json j = {{"version", version}, {"positives", Json::array()}, {"negatives", Json::array()}};
    for (const auto& r : positives) j["positives"].push_back(rectangle_json(r));
    for (const auto& r : negatives) j["negatives"].push_back(rectangle_json(r));
    return j.dump();
  }
  std::vector<std::string> log() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  // A request that must be refused with `status`, a message holding `says`, and a log line.
  void expect_refused(const std::pair<int, Json>& answer, int status, const std::string& says) {
    EXPECT_EQ(answer.first, status) << answer.second.dump();
    ASSERT_TRUE(answer.second.is_object() && answer.second.contains("error")) << answer.second;
    const std::string message = answer.second["error"].get<std::string>();
    EXPECT_NE(message.find(says), std::string::npos) << message;
    const std::vector<std::string> lines = log();
    ASSERT_FALSE(lines.empty());
    EXPECT_NE(lines.back().find("refused"), std::string::npos) << lines.back();
    EXPECT_NE(lines.back().find(std::to_string(status)), std::string::npos) << lines.back();
  }

  fs::path root_, folder_;
  std::unique_ptr<label::LabelStore> store_;
  std::unique_ptr<label::Proposer> proposer_;
  std::unique_ptr<label::LabelApi> api_;
  std::unique_ptr<label::LabelServer> server_;
  std::unique_ptr<httplib::Client> client_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mutex_;
  std::vector<std::string> log_;
};

TEST_F(LabelHttp, ListsTheImagesLabelledAndNot) {
  const auto [status, j] = get("/api/images");
  ASSERT_EQ(status, 200);
  EXPECT_EQ(j["order"], "folder");
  ASSERT_EQ(j["images"].size(), 3u);
  EXPECT_EQ(j["images"][0]["name"], "pcd0100");
  EXPECT_EQ(j["images"][0]["folder"], "01");
  EXPECT_TRUE(j["images"][0]["labelled"].get<bool>());
  EXPECT_EQ(j["images"][0]["positives"], 2);
  EXPECT_EQ(j["images"][0]["negatives"], 1);
  EXPECT_TRUE(j["images"][0]["has_depth"].get<bool>());
  EXPECT_FALSE(j["images"][1]["labelled"].get<bool>());
  EXPECT_FALSE(j["images"][2]["has_depth"].get<bool>());
  EXPECT_EQ(get("/api/info").second["images"], 3);
  EXPECT_EQ(get("/").second, "<p>page</p>");
}

TEST_F(LabelHttp, LoadsAnImagesRectanglesPictureAndDepth) {
  const auto [status, j] = get("/api/images/pcd0100");
  ASSERT_EQ(status, 200);
  EXPECT_EQ(j["width"], 640);
  EXPECT_EQ(j["height"], 480);
  ASSERT_EQ(j["positives"].size(), 2u);
  EXPECT_EQ(j["positives"][1][0][0].get<double>(), 280.5);
  EXPECT_EQ(j["positives"][1][0][1].get<double>(), 195.25);
  ASSERT_EQ(j["negatives"].size(), 1u);
  EXPECT_EQ(j["version"].get<std::string>().size(), 16u);
  const httplib::Result picture = client_->Get("/api/images/pcd0101/image");
  ASSERT_TRUE(picture);
  EXPECT_EQ(picture->body, read_text(folder_ / "01" / "pcd0101r.png"));
  const httplib::Result depth = client_->Get("/api/images/pcd0100/depth");
  ASSERT_TRUE(depth);
  const cv::Mat grey = cv::imdecode(
      std::vector<unsigned char>(depth->body.begin(), depth->body.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(grey.size(), cv::Size(640, 480));
  // The bar (0.65 m) is nearer than the board (0.70 m): brighter.
  EXPECT_GT(grey.at<unsigned char>(220, 300), grey.at<unsigned char>(50, 50));
  expect_refused(get("/api/images/pcd0101/depth"), 404, "has no depth");
}

TEST_F(LabelHttp, SavesCornellFilesThatTheReaderReadsBack) {
  const std::string version = get("/api/images/pcd0101").second["version"];
  const grasp::GraspRectangle drawn({cv::Point2d(301.1234, 180.5), cv::Point2d(341.25, 180.5),
                                     cv::Point2d(341.25, 260), cv::Point2d(301.1234, 260)});
  const grasp::GraspRectangle negative = testing::axis_rectangle(10, 10, 50, 30);
  const auto [status, j] = put("pcd0101", save_body(version, {drawn}, {negative}));
  ASSERT_EQ(status, 200) << j;
  EXPECT_NE(j["version"], version);
  EXPECT_NE(log().back().find("saved pcd0101: 1 positive, 1 negative"), std::string::npos);
  EXPECT_EQ(read_text(folder_ / "01" / "pcd0101cpos.txt"),
            "301.123 180.5 \r\n341.25 180.5 \r\n341.25 260 \r\n301.123 260\r\n");
  const data::GraspDataset dataset(folder_);
  ASSERT_EQ(dataset.size(), 2u);  // pcd0100 and now pcd0101; pcd0102 stays unlabelled
  const data::Sample& s = dataset[1];
  EXPECT_EQ(s.name, "pcd0101");
  ASSERT_EQ(s.positives.size(), 1u);
  ASSERT_EQ(s.negatives.size(), 1u);
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(s.positives[0].corner(c).x, drawn.corner(c).x, 1e-3);
    EXPECT_NEAR(s.positives[0].corner(c).y, drawn.corner(c).y, 1e-3);
    EXPECT_EQ(s.negatives[0].corner(c), negative.corner(c));
  }
  // The page's next load sees the saved version; no temporary file is left beside the labels.
  EXPECT_EQ(get("/api/images/pcd0101").second["version"], j["version"]);
  for (const fs::directory_entry& e : fs::directory_iterator(folder_ / "01"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // An empty save keeps empty files: labelled with no rectangle.
  const auto cleared = put("pcd0101", save_body(j["version"], {}));
  ASSERT_EQ(cleared.first, 200);
  EXPECT_EQ(read_text(folder_ / "01" / "pcd0101cpos.txt"), "");
}

TEST_F(LabelHttp, TheLaterOfTwoTabsIsRefusedAndNothingIsLost) {
  const std::string loaded = get("/api/images/pcd0100").second["version"];  // both tabs load
  const auto first = put("pcd0100", save_body(loaded, {testing::axis_rectangle(1, 1, 30, 30)}));
  ASSERT_EQ(first.first, 200);
  const std::string after_first = read_text(folder_ / "01" / "pcd0100cpos.txt");
  expect_refused(put("pcd0100", save_body(loaded, {testing::axis_rectangle(5, 5, 40, 40)})), 409,
                 "changed since they were loaded");
  EXPECT_EQ(read_text(folder_ / "01" / "pcd0100cpos.txt"), after_first);
  // A change by another program is a conflict too.
  std::ofstream(folder_ / "01" / "pcd0100cneg.txt", std::ios::binary | std::ios::app) << "1 2 \r\n";
  expect_refused(put("pcd0100", save_body(first.second["version"], {})), 409, "reload the image");
}

TEST_F(LabelHttp, RefusesPathsOutsideTheFolderAndUnknownNames) {
  expect_refused(get("/api/images/..%2F..%2Fetc%2Fpasswd"), 400, "climbs out");
  expect_refused(get("/api/images/pcd0100/../../../etc/passwd"), 400, "climbs out");
  expect_refused(get("/%2e%2e/%2e%2e/etc/passwd"), 400, "climbs out");
  expect_refused(get("/etc/passwd"), 404, "nothing is served");
  expect_refused(get("/api/images/passwd"), 400, "no image name");
  expect_refused(get("/api/images/pcd9999"), 404, "no image named 'pcd9999'");
  expect_refused(get("/api/images/pcd0100/../pcd0101"), 400, "climbs out");
  // A picture and a label file that are symlinks out of the folder.
  const fs::path outside = root_ / "outside.txt";
  std::ofstream(outside) << "secret";
  fs::remove(folder_ / "01" / "pcd0102r.png");
  fs::create_symlink(outside, folder_ / "01" / "pcd0102r.png");
  expect_refused(get("/api/images/pcd0102/image"), 403, "outside the folder");
  fs::create_symlink(outside, folder_ / "01" / "pcd0101cpos.txt");
  expect_refused(get("/api/images/pcd0101"), 403, "outside the folder");
  expect_refused(put("pcd0101", save_body("x", {})), 403, "outside the folder");
  EXPECT_EQ(read_text(outside), "secret");
}

TEST_F(LabelHttp, RefusesMalformedSavesAndLeavesTheFilesAlone) {
  const std::string version = get("/api/images/pcd0100").second["version"];
  const std::string before = read_text(folder_ / "01" / "pcd0100cpos.txt");
  const Json square = rectangle_json(testing::axis_rectangle(10, 10, 20, 20));
  const auto body = [&](const Json& positives) {
    return Json{{"version", version}, {"positives", positives}, {"negatives", Json::array()}}
        .dump();
  };
  expect_refused(put("pcd0100", "{\"version\": "), 400, "malformed JSON");
  // A number no double holds is nlohmann's out_of_range, not its parse_error (found by fuzzing).
  expect_refused(put("pcd0100", "{\"version\": \"" + version + "\", \"positives\": 1e7777777725}"),
                 400, "malformed JSON");
  expect_refused(put("pcd0100", "[1, 2]"), 400, "not a JSON object");
  expect_refused(put("pcd0100", R"({"positives": [], "negatives": []})"), 400, "'version'");
  expect_refused(put("pcd0100", Json{{"version", version}, {"positives", Json::array()}}.dump()),
                 400, "'negatives' is missing");
  expect_refused(put("pcd0100", body(Json::object())), 400, "not a list of rectangles");
  expect_refused(put("pcd0100", body({{{1, 2}, {3, 4}, {5, 6}}})), 400,
                 "positives[0]: a rectangle is a list of four");
  expect_refused(put("pcd0100", body({{{1, 2}, {3, 4}, {5, 6}, {"7", 8}}})), 400,
                 "positives[0][3]: a corner is [x, y]");
  expect_refused(put("pcd0100", body({{{1, 2}, {3, 4}, {5, 6}, {7, 1e300}}})), 400,
                 "far outside the 640x480 image");
  expect_refused(put("pcd0100", body({{{1, 2}, {1, 2}, {1, 2}, {1, 2}}})), 400, "degenerate");
  expect_refused(put("pcd0100", body(Json::array({square, square, {{1, 2}}}))), 400,
                 "positives[2]");
  // Absurd sizes: too many rectangles, too large a body (beyond the API's limit, and beyond the
  // server's, where httplib refuses it before the API sees it).
  expect_refused(put("pcd0100", body(Json(std::vector<Json>(1001, square)))), 413,
                 "more than the 1000 allowed");
  expect_refused(put("pcd0100", std::string(label::kMaxBodyBytes + 10, ' ')), 413,
                 "more than the 1048576 allowed");
  const httplib::Result huge = client_->Put(
      "/api/images/pcd0100/labels", std::string(3 * label::kMaxBodyBytes, ' '), "application/json");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 413);
  // Wrong methods and parameters.
  const httplib::Result post =
      client_->Post("/api/images/pcd0100/labels", body({}), "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  expect_refused(get("/api/images/pcd0100/labels"), 405, "takes PUT only");
  expect_refused(get("/api/images?order=best"), 400, "unknown order 'best'");
  expect_refused(get("/api/images?order=random&seed=-3"), 400, "seed '-3'");
  expect_refused(get("/api/images?order=uncertainty"), 400, "needs a network");
  expect_refused(get("/api/images/pcd0100/proposals"), 404, "without --checkpoint");
  EXPECT_EQ(read_text(folder_ / "01" / "pcd0100cpos.txt"), before);
}

TEST_F(LabelHttp, ProposalsAndTheUncertaintyOrderAreTheDetectorsOwn) {
  restart_with_proposals();
  detect::DetectorOptions options;
  options.peaks.max_peaks = 3;
  const detect::GraspDetector detector(kCheckpoint, options);
  std::vector<double> peaks;
  for (const std::string name : {"pcd0101", "pcd0102"}) {
    const auto [status, j] = get("/api/images/" + name + "/proposals");
    ASSERT_EQ(status, 200) << j;
    const cv::Mat bgr = cv::imread(store_->image(name).files.rgb.string());
    const detect::Detection d = detector.detect(bgr);
    double peak = 0;
    cv::minMaxLoc(d.maps.quality, nullptr, &peak);
    EXPECT_NEAR(j["peak"].get<double>(), peak, 1e-6);
    peaks.push_back(peak);
    ASSERT_EQ(j["grasps"].size(), d.grasps.size());
    for (std::size_t g = 0; g < d.grasps.size(); ++g) {
      const grasp::GraspRectangle r = d.grasps[g].grasp.as_rectangle();
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(j["grasps"][g]["corners"][c][0].get<double>(), r.corner(c).x, 1e-9);
        EXPECT_NEAR(j["grasps"][g]["corners"][c][1].get<double>(), r.corner(c).y, 1e-9);
      }
    }
  }
  ASSERT_NE(peaks[0], peaks[1]) << "the two pictures differ, so should their peaks";
  const auto [status, j] = get("/api/images?order=uncertainty");
  ASSERT_EQ(status, 200);
  ASSERT_EQ(j["images"].size(), 3u);
  const bool first_less_sure = peaks[0] < peaks[1];
  EXPECT_EQ(j["images"][0]["name"], first_less_sure ? "pcd0101" : "pcd0102");
  EXPECT_EQ(j["images"][1]["name"], first_less_sure ? "pcd0102" : "pcd0101");
  EXPECT_EQ(j["images"][2]["name"], "pcd0100");  // labelled: last
  EXPECT_FALSE(j["images"][2].contains("peak"));
}

// A depth network proposes on the image with depth only; the others say why they have none. The
// proposals written as prediction files are the API's, and never inside the folder.
TEST_F(LabelHttp, ADepthNetworkProposesWhereThereIsDepth) {
  const fs::path checkpoint = root_ / "depth_ggcnn2.safetensors";
  models::save_checkpoint(
      checkpoint,
      *models::make_model("ggcnn2", R"({"input_channels": 1, "filters": [8, 8, 16, 8]})"), {});
  const label::Proposer proposer(checkpoint, 2);
  const label::ImageProposals with_depth = proposer.propose(*store_, "pcd0100");
  EXPECT_TRUE(with_depth.unavailable.empty());
  EXPECT_TRUE(std::isfinite(with_depth.peak));
  const label::ImageProposals without = proposer.propose(*store_, "pcd0101");
  EXPECT_TRUE(std::isnan(without.peak));
  EXPECT_NE(without.unavailable.find("needs depth and pcd0101 has none"), std::string::npos);
  EXPECT_EQ(label::write_proposals(*store_, proposer, root_ / "proposals"), 1);
  const std::vector<grasp::GraspRectangle> written =
      data::read_rectangle_file(root_ / "proposals" / "pcd0100grasps.txt").rectangles;
  ASSERT_EQ(written.size(), with_depth.grasps.size());
  for (std::size_t g = 0; g < written.size(); ++g)
    EXPECT_NEAR(written[g].corner(2).x, with_depth.grasps[g].rectangle.corner(2).x, 1e-3);
  EXPECT_FALSE(fs::exists(root_ / "proposals" / "pcd0101grasps.txt"));
  EXPECT_THROW(label::write_proposals(*store_, proposer, folder_ / "proposals"), FileError);
  EXPECT_FALSE(fs::exists(folder_ / "proposals"));
}

}  // namespace
}  // namespace vqgrasp
