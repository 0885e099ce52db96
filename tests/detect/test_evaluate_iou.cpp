// evaluate_iou end to end on the real Cornell samples (../shared/data/cornell/01), with the
// ground-truth positives given back as predictions: as they are, turned by 45 degrees, shifted
// along the grasp axis by half the opening (checked against OpenCV's convex intersection), with a
// file missing; exit codes, --json and --out; images without a detected grasp and the spread of
// the Q peaks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tool_runner.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/detect/width_calibration.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;
using grasp::GraspRectangle;
using Json = nlohmann::json;

const fs::path kCornell = testing::cornell_dir();

class EvaluateIou : public testing::CornellToolTest {
 protected:
  void SetUp() override {
    CornellToolTest::SetUp();
    if (!IsSkipped()) fs::create_directories(dir_ / "predictions");
  }

  // Writes every sample's positives, each changed by `change`, as its prediction file.
  template <typename Change>
  void write_predictions(const data::GraspDataset& dataset, Change change) {
    for (const data::Sample& s : dataset.samples()) {
      std::vector<GraspRectangle> out;
      for (const GraspRectangle& r : s.positives) out.push_back(change(r));
      data::write_rectangle_file(dir_ / "predictions" / ("pcd" + s.id + "grasps.txt"), out);
    }
  }

  testing::ToolRun evaluate(const std::string& extra = "--json") {
    return testing::run_tool("evaluate_iou", "--data '" + kCornell.string() + "' --predictions '" +
                                                 (dir_ / "predictions").string() + "' " + extra);
  }
};

// Independent of the library's clipping: OpenCV's intersectConvexConvex.
double opencv_iou(const GraspRectangle& a, const GraspRectangle& b) {
  auto points = [](const GraspRectangle& r) {
    std::vector<cv::Point2f> p;
    for (const cv::Point2d& c : r.corners()) p.emplace_back(c);
    return p;
  };
  std::vector<cv::Point2f> overlap;
  const double inter = cv::intersectConvexConvex(points(a), points(b), overlap);
  return inter / (a.area() + b.area() - inter);
}

double angle_gap_degrees(const GraspRectangle& a, const GraspRectangle& b) {
  double d = std::fmod(std::abs(a.angle() - b.angle()), kPi);
  return std::min(d, kPi - d) * 180 / kPi;
}

TEST_F(EvaluateIou, GroundTruthAsPredictionsScoresEverything) {
  const data::GraspDataset dataset(kCornell);
  write_predictions(dataset, [](const GraspRectangle& r) { return r; });
  const testing::ToolRun run = evaluate();
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(run.out);
  EXPECT_DOUBLE_EQ(j["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(j["images"].get<int>(), 20);
  EXPECT_EQ(j["per_image"].size(), 20u);
  EXPECT_LT(j["ci95"][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["ci95"][1].get<double>(), 1.0);
  EXPECT_EQ(j["per_image"][0]["id"], "pcd0100");
  for (const Json& row : j["per_image"]) {
    EXPECT_TRUE(row["success"].get<bool>()) << row;
    EXPECT_NEAR(row["best_iou"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(row["angle_error_deg"].get<double>(), 0.0, 1e-9);
  }
}

TEST_F(EvaluateIou, EveryPredictionTurnedBy45DegreesScoresNothing) {
  const data::GraspDataset dataset(kCornell);
  for (const double sense : {1.0, -1.0}) {
    write_predictions(
        dataset, [&](const GraspRectangle& r) { return r.rotated(sense * kPi / 4, r.centre()); });
    const testing::ToolRun run = evaluate();
    ASSERT_EQ(run.status, 0) << run.err;
    const Json j = Json::parse(run.out);
    EXPECT_DOUBLE_EQ(j["accuracy"].get<double>(), 0.0) << "sense " << sense << "\n" << j.dump(1);
  }
}

TEST_F(EvaluateIou, ShiftAlongTheGraspAxisMatchesAnIndependentComputation) {
  const data::GraspDataset dataset(kCornell);
  auto shift = [](const GraspRectangle& r) {
    const cv::Point2d axis = r.corner(1) - r.corner(0);
    return r.translated(axis * 0.5);  // half the opening along the axis
  };
  write_predictions(dataset, shift);
  const testing::ToolRun run = evaluate();
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(run.out);
  ASSERT_EQ(j["per_image"].size(), dataset.size());
  int successes = 0;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const data::Sample& s = dataset[i];
    // The prediction as the tool reads it (the file keeps three decimals).
    const GraspRectangle top =
        data::read_rectangle_file(dir_ / "predictions" / ("pcd" + s.id + "grasps.txt"))
            .rectangles.front();
    EXPECT_NEAR(cv::norm(top.centre() - shift(s.positives.front()).centre()), 0.0, 1e-3);
    double best = 0, gap = 1e9;
    for (const GraspRectangle& t : s.positives) {
      const double g = angle_gap_degrees(top, t);
      gap = std::min(gap, g);
      if (g <= 30) best = std::max(best, opencv_iou(top, t));
    }
    const Json& row = j["per_image"][i];
    EXPECT_EQ(row["id"], "pcd" + s.id);
    EXPECT_NEAR(row["best_iou"].get<double>(), best, 1e-4) << s.id;
    EXPECT_NEAR(row["angle_error_deg"].get<double>(), gap, 1e-6) << s.id;
    EXPECT_EQ(row["success"].get<bool>(), best > 0.25) << s.id;
    successes += best > 0.25;
  }
  EXPECT_NEAR(j["accuracy"].get<double>(), successes / 20.0, 1e-12);
}

TEST_F(EvaluateIou, MissingPredictionFileIsAListedFailure) {
  const data::GraspDataset dataset(kCornell);
  write_predictions(dataset, [](const GraspRectangle& r) { return r; });
  fs::remove(dir_ / "predictions" / "pcd0103grasps.txt");
  const testing::ToolRun run = evaluate();
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(run.out);
  EXPECT_NEAR(j["accuracy"].get<double>(), 19.0 / 20.0, 1e-12);
  EXPECT_EQ(j["missing"], Json::array({"pcd0103"}));
  EXPECT_FALSE(j["per_image"][3]["success"].get<bool>());
  EXPECT_TRUE(j["per_image"][3]["missing"].get<bool>());
  const testing::ToolRun text = evaluate("");
  EXPECT_NE(text.out.find("pcd0103"), std::string::npos) << text.out;
}

TEST_F(EvaluateIou, NanRowsAreDroppedAsTheReaderDropsThem) {
  const data::GraspDataset dataset(kCornell);
  write_predictions(dataset, [](const GraspRectangle& r) { return r; });
  // pcd0100: a NaN rectangle first, then a far-away one, then the ground truth.
  const fs::path file = dir_ / "predictions" / "pcd0100grasps.txt";
  std::ofstream out(file, std::ios::binary);
  out << "nan 1\r\n2 3\r\n4 5\r\n6 7\r\n"
      << "600 10\n610 10\n610 20\n600 20\n";
  out.close();
  const testing::ToolRun run = evaluate();
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(run.out);
  EXPECT_FALSE(j["per_image"][0]["success"].get<bool>());  // the far-away one is now top-1
  EXPECT_FALSE(j["per_image"][0]["missing"].get<bool>());
  EXPECT_NEAR(j["accuracy"].get<double>(), 19.0 / 20.0, 1e-12);
  const testing::ToolRun top2 = evaluate("--json --top-n 2");
  EXPECT_NEAR(Json::parse(top2.out)["accuracy"].get<double>(), 19.0 / 20.0, 1e-12);
}

TEST_F(EvaluateIou, PredictionsMayMirrorTheDatasetFolders) {
  // The positives as predictions under predictions/01/, the dataset read from its parent.
  const data::GraspDataset dataset(kCornell.parent_path());
  fs::create_directories(dir_ / "predictions" / "01");
  for (const data::Sample& s : dataset.samples())
    data::write_rectangle_file(dir_ / "predictions" / "01" / ("pcd" + s.id + "grasps.txt"),
                               s.positives);
  const testing::ToolRun run = testing::run_tool(
      "evaluate_iou", "--data '" + kCornell.parent_path().string() + "' --predictions '" +
                          (dir_ / "predictions").string() + "' --json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_DOUBLE_EQ(Json::parse(run.out)["accuracy"].get<double>(), 1.0);
}

// A predictor with Q maps whose peaks are 0.1, 0.3, 0.5, 0.7 on the first four images and a grasp
// only on the two above 0.4: two images undetected, peaks min 0.1, median 0.4, max 0.7.
TEST_F(EvaluateIou, CountsUndetectedImagesAndSpreadsTheQPeaks) {
  const data::GraspDataset dataset(kCornell);
  std::map<std::string, double> peak;
  const std::vector<std::size_t> first_four{0, 1, 2, 3};
  for (std::size_t i : first_four) peak[dataset[i].id] = 0.1 + 0.2 * static_cast<double>(i);
  const detect::Predictor predict = [&](const data::Sample& s) {
    detect::ImagePrediction p;
    p.maps.quality = cv::Mat(8, 8, CV_32FC1, cv::Scalar(0.0));
    p.maps.quality.at<float>(3, 4) = static_cast<float>(peak.at(s.id));
    if (peak.at(s.id) > 0.4) p.grasps.push_back(s.positives.front());
    return std::optional<detect::ImagePrediction>(p);
  };
  const detect::Evaluation e = detect::evaluate(dataset, first_four, predict);
  EXPECT_EQ(e.undetected, 2u);
  EXPECT_EQ(e.summary.successes, 2);
  EXPECT_EQ(e.quality_peaks.images, 4u);
  EXPECT_NEAR(e.quality_peaks.min, 0.1, 1e-6);
  EXPECT_NEAR(e.quality_peaks.median, 0.4, 1e-6);
  EXPECT_NEAR(e.quality_peaks.max, 0.7, 1e-6);
  EXPECT_FALSE(e.images[0].detected);
  EXPECT_TRUE(e.images[3].detected);
  EXPECT_NE(detect::describe(e).find("no grasp detected on 2 of 4 images; Q peak min 0.100, "
                                     "median 0.400, max 0.700"),
            std::string::npos)
      << detect::describe(e);
  const Json j = Json::parse(detect::to_json(e));
  EXPECT_EQ(j["undetected"], 2);
  EXPECT_NEAR(j["quality_peak"]["median"].get<double>(), 0.4, 1e-6);
  EXPECT_NEAR(j["per_image"][1]["quality_peak"].get<double>(), 0.3, 1e-6);
}

// Predictions that are each image's first positive widened by 1.5, 2 and 1 (then again 1.5): the
// ratios are those factors (the nearest true rectangle is the one widened), their quartiles
// 1.375 / 1.5 / 1.625, and an image without a detection has none.
TEST_F(EvaluateIou, OpeningRatiosCompareTheTopDetectionWithTheNearestTruth) {
  const data::GraspDataset dataset(kCornell);
  const std::vector<std::size_t> first_five{0, 1, 2, 3, 4};
  const double factors[] = {1.5, 2.0, 1.0, 1.5, 0.0};
  const detect::Predictor predict = [&](const data::Sample& s) {
    detect::ImagePrediction p;
    const std::size_t i = static_cast<std::size_t>(&s - &dataset[0]);
    if (factors[i] > 0) {
      grasp::Grasp g = s.positives.front().as_grasp();
      g.opening *= factors[i];
      p.grasps.push_back(g.as_rectangle());
    }
    return std::optional<detect::ImagePrediction>(p);
  };
  const detect::Evaluation e = detect::evaluate(dataset, first_five, predict);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(e.images[i].opening_ratio, factors[i], 1e-9);
  EXPECT_TRUE(std::isnan(e.images[4].opening_ratio));
  EXPECT_EQ(e.opening_ratios.images, 4u);
  EXPECT_NEAR(e.opening_ratios.q1, 1.375, 1e-9);
  EXPECT_NEAR(e.opening_ratios.median, 1.5, 1e-9);
  EXPECT_NEAR(e.opening_ratios.q3, 1.625, 1e-9);
  EXPECT_NE(detect::describe(e).find("opening ratio median 1.50 (quartiles 1.3"), std::string::npos)
      << detect::describe(e);
  const Json j = Json::parse(detect::to_json(e));
  EXPECT_NEAR(j["opening_ratio"]["median"].get<double>(), 1.5, 1e-9);
  EXPECT_TRUE(j["per_image"][4]["opening_ratio"].is_null());
  // The width calibration these images call for: the calibration used over the median ratio;
  // none from the image without a detection alone.
  EXPECT_NEAR(detect::width_calibration(e).value_or(0), 1 / 1.5, 1e-9);
  EXPECT_NEAR(detect::width_calibration(e, 0.5).value_or(0), 0.5 / 1.5, 1e-9);
  EXPECT_FALSE(detect::width_calibration(detect::evaluate(dataset, {4}, predict)).has_value());
}

TEST_F(EvaluateIou, PredictionFilesHaveNoQPeaks) {
  const data::GraspDataset dataset(kCornell);
  write_predictions(dataset, [](const GraspRectangle& r) { return r; });
  const Json j = Json::parse(evaluate().out);
  EXPECT_EQ(j["undetected"], 0);
  EXPECT_EQ(j["quality_peak"]["images"], 0);
  EXPECT_TRUE(j["quality_peak"]["median"].is_null());
  EXPECT_TRUE(j["per_image"][0]["quality_peak"].is_null());
  EXPECT_TRUE(j["per_image"][0]["detected"].get<bool>());
}

TEST_F(EvaluateIou, OutWritesCsvJsonAndOverlays) {
  const data::GraspDataset dataset(kCornell);
  write_predictions(dataset, [](const GraspRectangle& r) { return r.translated({15, 0}); });
  const testing::ToolRun run =
      evaluate("--json --out '" + (dir_ / "out").string() + "' --overlays 3 --split kfold:5:0");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json printed = Json::parse(run.out);
  std::ifstream file(dir_ / "out" / "results.json");
  EXPECT_EQ(Json::parse(file), printed);
  std::ifstream csv(dir_ / "out" / "results.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(
      header,
      "id,folder,success,best_iou,angle_error_deg,missing,detected,quality_peak,opening_ratio");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 4);  // fold 0 of 5 over 20 images
  for (const char* id : {"pcd0100", "pcd0101", "pcd0102"}) {
    const cv::Mat png =
        cv::imread((dir_ / "out" / "overlays" / (std::string(id) + ".png")).string());
    EXPECT_EQ(png.size(), cv::Size(640, 480)) << id;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / "overlays" / "pcd0103.png"));
}

TEST_F(EvaluateIou, ExitCodes) {
  EXPECT_EQ(testing::run_tool("evaluate_iou", "--help").status, 0);
  EXPECT_EQ(testing::run_tool("evaluate_iou", "--version").status, 0);
  const testing::ToolRun usage = evaluate("--split sideways");
  EXPECT_EQ(usage.status, 2);
  EXPECT_NE(usage.err.find("sideways"), std::string::npos) << usage.err;
  EXPECT_EQ(evaluate("--no-such-option").status, 2);
  const testing::ToolRun missing = testing::run_tool(
      "evaluate_iou", "--data '" + (dir_ / "nothing").string() + "' --predictions '" +
                          (dir_ / "predictions").string() + "'");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("nothing"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace vqgrasp
