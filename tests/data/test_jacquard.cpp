// The Jacquard reader: grasp lines to rectangles (the convention, the round trip rectangle ->
// line -> rectangle, every malformed line a FileError with file and line), the object-folder
// layout (order, incomplete samples, misplaced files, depth choice with stereo holes inpainted),
// the dataset kind detected from the folder, and the real samples: their counts, their depth,
// the convention checked against the object masks, and an overlay PNG in the tests' output.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "temp_dir.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/jacquard_grasp_file.hpp"
#include "vqgrasp/data/summary.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {
using testing::TempDir;
namespace fs = std::filesystem;

const std::string kObject = "1a2b3c";

void write_png(const fs::path& path) {
  testing::write_flat_png(path, {16, 16});
}

// "<n>_<object>_" inside the object's folder.
std::string stem(const std::string& object, int n) {
  return object + "/" + std::to_string(n) + "_" + object + "_";
}

void write_sample(const TempDir& dir, const std::string& object, int n,
                  const std::string& grasps = "8;8;0;6;2\r\n") {
  write_png(dir.path() / (stem(object, n) + "RGB.png"));
  dir.write(stem(object, n) + "grasps.txt", grasps);
}

// The FileError of reading `text` as a grasp file ("file:N: what"); "" when none.
std::string error_of(const std::string& text) {
  TempDir dir;
  const fs::path path = dir.write("g_grasps.txt", text);
  try {
    read_jacquard_grasp_file(path);
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}
}  // namespace

TEST(JacquardGrasp, ThetaIsClockwiseOnScreenAndWIsTheOpening) {
  // theta = 30 degrees: the closing direction points right and down (image y grows downwards).
  const grasp::GraspRectangle r = to_rectangle({100, 50, 30, 40, 10});
  EXPECT_NEAR(r.angle(), -deg_to_rad(30), 1e-12);
  EXPECT_NEAR(r.opening(), 40, 1e-12);
  EXPECT_NEAR(r.jaw(), 10, 1e-12);
  EXPECT_NEAR(r.centre().x, 100, 1e-12);
  EXPECT_NEAR(r.centre().y, 50, 1e-12);
  const cv::Point2d along = r.corner(1) - r.corner(0);
  EXPECT_GT(along.x, 0);
  EXPECT_GT(along.y, 0);
  EXPECT_NEAR(along.y / along.x, std::tan(deg_to_rad(30)), 1e-12);
}

TEST(JacquardGrasp, RectangleToLineToRectangleIsTheSameRectangle) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> position(0, 1024), angle(-kPi, kPi), size(1, 200);
  TempDir dir;
  std::vector<grasp::GraspRectangle> rectangles;
  for (int i = 0; i < 500; ++i)
    rectangles.push_back(grasp::Grasp{
        {position(rng), position(rng)}, grasp::fold_angle(angle(rng)), size(rng), size(rng)}
                             .as_rectangle());
  const fs::path path = dir.path() / "0_x_grasps.txt";
  write_jacquard_grasp_file(path, rectangles);
  const JacquardGraspFile back = read_jacquard_grasp_file(path);
  ASSERT_EQ(back.rectangles.size(), rectangles.size());
  EXPECT_EQ(back.dropped_nan, 0);
  for (std::size_t i = 0; i < rectangles.size(); ++i) {
    const JacquardGrasp line = to_jacquard_grasp(rectangles[i]);
    EXPECT_GT(line.theta, -90.0);
    EXPECT_LE(line.theta, 90.0);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(back.rectangles[i].corner(k).x, rectangles[i].corner(k).x, 1e-5) << i;
      EXPECT_NEAR(back.rectangles[i].corner(k).y, rectangles[i].corner(k).y, 1e-5) << i;
    }
  }
}

TEST(JacquardGrasp, ReadsCrlfBlankLinesAndDropsNanLines) {
  TempDir dir;
  const fs::path path =
      dir.write("0_x_grasps.txt", "10;20;-45;30;5\r\n\r\n10;20;-45;30;8 \r\nnan;1;2;3;4\r\n");
  const JacquardGraspFile f = read_jacquard_grasp_file(path);
  ASSERT_EQ(f.rectangles.size(), 2u);
  EXPECT_EQ(f.dropped_nan, 1);
  EXPECT_NEAR(f.rectangles[0].angle(), deg_to_rad(45), 1e-12);
  EXPECT_NEAR(f.rectangles[1].jaw(), 8, 1e-12);
}

TEST(JacquardGrasp, EveryMalformedLineIsAFileErrorNamingFileAndLine) {
  EXPECT_NE(error_of("1;2;3;4;5\r\n1;2;3;4\r\n").find("_grasps.txt:2: "), std::string::npos);
  EXPECT_NE(error_of("1;2;3;4;5\r\n1;2;3;4\r\n").find("five numbers"), std::string::npos);
  EXPECT_NE(error_of("1;2;3;4;5;6\n").find("found 6 fields"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 4 5\n").find("found 1 fields"), std::string::npos);
  EXPECT_NE(error_of("\n1;2;x;4;5\n").find("theta is not a number: \"x\""), std::string::npos);
  EXPECT_NE(error_of("\n1;2;x;4;5\n").find("_grasps.txt:2: "), std::string::npos);
  EXPECT_NE(error_of("1;2;3;inf;5\n").find("w is not a number"), std::string::npos);
  EXPECT_NE(error_of("1;;3;4;5\n").find("y is not a number"), std::string::npos);
  EXPECT_NE(error_of("1;2;3;4;0\n").find("h must be a positive size"), std::string::npos);
  EXPECT_NE(error_of("1;2;3;-4;5\n").find("w must be a positive size"), std::string::npos);
  EXPECT_EQ(error_of("1;2;3;4;5\n 1 ; 2 ; 3 ; 4 ; 5 \n"), "");
}

TEST(JacquardDataset, FindsSamplesByObjectFolderAndImageNumber) {
  TempDir dir;
  write_sample(dir, "bbb", 0);
  write_sample(dir, "aaa", 10);
  write_sample(dir, "aaa", 2, "8;8;0;6;2\r\n8;8;0;6;4\r\nnan;8;0;6;4\r\n");
  write_png(dir.path() / (stem("aaa", 3) + "RGB.png"));       // no grasps: incomplete
  dir.write(stem("bbb", 1) + "grasps.txt", "8;8;0;6;2\r\n");  // no image: incomplete
  dir.write("aaa/notes.txt", "ignored");
  EXPECT_EQ(detect_dataset_kind(dir.path()), DatasetKind::kJacquard);
  const GraspDataset d(dir.path());
  EXPECT_EQ(d.kind(), DatasetKind::kJacquard);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].id, "2_aaa");
  EXPECT_EQ(d[0].name, "2_aaa");
  EXPECT_EQ(d[0].folder, "aaa");
  EXPECT_EQ(d[0].positives.size(), 2u);
  EXPECT_EQ(d[0].dropped_nan_positive, 1);
  EXPECT_EQ(d[0].framing, Framing::kWholeImage);
  EXPECT_TRUE(d[0].negatives.empty());
  EXPECT_EQ(d[1].id, "10_aaa");
  EXPECT_EQ(d[2].id, "0_bbb");
  ASSERT_EQ(d.incomplete().size(), 2u);
  EXPECT_EQ(d.incomplete()[0].id, "3_aaa");
  EXPECT_EQ(d.incomplete()[0].missing, "grasps.txt");
  EXPECT_EQ(d.incomplete()[1].id, "1_bbb");
  EXPECT_EQ(d.incomplete()[1].missing, "RGB.png");
  ASSERT_EQ(d.unlabelled().size(), 1u);  // the image without grasps, for a phase 1
  EXPECT_EQ(d.unlabelled()[0].id, "3_aaa");
  EXPECT_EQ(d.unlabelled()[0].files.rgb, dir.path() / (stem("aaa", 3) + "RGB.png"));
  EXPECT_TRUE(d.unlabelled()[0].positives.empty());
  EXPECT_EQ(d.unlabelled()[0].framing, Framing::kWholeImage);
  EXPECT_EQ(default_split(d.kind()), "object");
}

TEST(JacquardDataset, AMalformedGraspFileOrAMisplacedFileIsAFileError) {
  {
    TempDir dir;
    write_sample(dir, kObject, 0, "8;8;0;6;2\r\n8;8;0;6\r\n");
    try {
      GraspDataset d(dir.path());
      FAIL() << "no error";
    } catch (const FileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("0_" + kObject + "_grasps.txt:2: "), std::string::npos) << what;
    }
  }
  TempDir dir;
  write_sample(dir, kObject, 0);
  write_png(dir.path() / kObject / "1_other_RGB.png");
  EXPECT_THROW(GraspDataset d(dir.path()), FileError);
}

TEST(JacquardDataset, KindIsDetectedOrGivenAndACornellFolderStaysCornell) {
  TempDir dir;
  write_sample(dir, kObject, 0);
  const GraspDataset as_cornell(dir.path(), {DatasetKind::kCornell});
  EXPECT_EQ(as_cornell.kind(), DatasetKind::kCornell);
  EXPECT_EQ(as_cornell.size(), 0u);
  dir.write("pcd0100cpos.txt", "1 1\n5 1\n5 3\n1 3\n");
  EXPECT_EQ(detect_dataset_kind(dir.path()), DatasetKind::kCornell);
  EXPECT_EQ(detect_dataset_kind(TempDir().path()), DatasetKind::kCornell);
  EXPECT_THROW(detect_dataset_kind(dir.path() / "absent"), FileError);
  EXPECT_EQ(parse_dataset_kind("jacquard"), DatasetKind::kJacquard);
  EXPECT_EQ(to_string(parse_dataset_kind("cornell")), "cornell");
  EXPECT_THROW(parse_dataset_kind("Jacquard"), ValueError);
}

TEST(JacquardDataset, DepthIsThePerfectOneOrTheStereoOneWithItsHolesInpainted) {
  TempDir dir;
  write_sample(dir, kObject, 0);
  cv::Mat perfect(16, 16, CV_32FC1, cv::Scalar(1.5f));
  cv::Mat stereo(16, 16, CV_32FC1, cv::Scalar(1.4f));
  stereo(cv::Rect(6, 6, 3, 3)).setTo(-1.0f);
  ASSERT_TRUE(
      cv::imwrite((dir.path() / (stem(kObject, 0) + "perfect_depth.tiff")).string(), perfect));
  ASSERT_TRUE(
      cv::imwrite((dir.path() / (stem(kObject, 0) + "stereo_depth.tiff")).string(), stereo));
  const GraspDataset p(dir.path());
  EXPECT_EQ(cv::countNonZero(load_depth(p[0]) != 1.5f), 0);
  const GraspDataset s(dir.path(), {std::nullopt, JacquardDepth::kStereo});
  const cv::Mat filled = load_depth(s[0]);
  EXPECT_NEAR(filled.at<float>(7, 7), 1.4f, 1e-3);
  double lo = 0;
  cv::minMaxLoc(filled, &lo);
  EXPECT_GT(lo, 1.3);
  // Without the asked depth file the sample has no depth, which loading says.
  fs::remove(dir.path() / (stem(kObject, 0) + "stereo_depth.tiff"));
  EXPECT_THROW(load_depth(GraspDataset(dir.path(), {std::nullopt, JacquardDepth::kStereo})[0]),
               FileError);
}

TEST(RealJacquard, CountsMatchSources) {
  const fs::path root = testing::shared_jacquard_dir();
  if (root.empty()) GTEST_SKIP() << "shared Jacquard samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root);
  EXPECT_EQ(d.kind(), DatasetKind::kJacquard);
  EXPECT_EQ(d.size(), 33u);
  EXPECT_TRUE(d.incomplete().empty());
  std::size_t grasps = 0;
  int dropped = 0;
  std::set<std::string> objects;
  for (const Sample& s : d.samples()) {
    grasps += s.positives.size();
    dropped += s.dropped_nan_positive;
    objects.insert(s.folder);
    EXPECT_EQ(png_size(s.files.rgb), cv::Size(1024, 1024)) << s.name;
    EXPECT_FALSE(s.files.depth.empty()) << s.name;
    EXPECT_FALSE(s.files.mask.empty()) << s.name;
  }
  EXPECT_EQ(grasps, 3712u);
  EXPECT_EQ(dropped, 0);
  EXPECT_EQ(objects.size(), 7u);
  const cv::Mat depth = load_depth(d[0]);
  ASSERT_EQ(depth.size(), cv::Size(1024, 1024));
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_GT(lo, 1.3);
  EXPECT_LT(hi, 1.7);
}

// With theta clockwise on screen the fingers (the ends of the opening) land off the object and
// the centre on it; theta read counter-clockwise (the mirrored convention) puts far more
// fingers on the object. The masks are the dataset's own.
TEST(RealJacquard, TheConventionPutsFingersBesideTheObjectInItsMask) {
  const fs::path root = testing::shared_jacquard_dir();
  if (root.empty()) GTEST_SKIP() << "shared Jacquard samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root);
  long fingers = 0, off_stated = 0, off_mirrored = 0, centres_on = 0;
  for (const Sample& s : d.samples()) {
    const cv::Mat mask = cv::imread(s.files.mask.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(mask.empty()) << s.files.mask;
    const auto on_object = [&](const cv::Point2d& p) {
      const cv::Point q(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
      return q.inside(cv::Rect(0, 0, mask.cols, mask.rows)) && mask.at<uchar>(q) > 127;
    };
    for (const grasp::GraspRectangle& r : s.positives) {
      const grasp::Grasp g = r.as_grasp();
      centres_on += on_object(g.centre);
      for (double angle : {g.angle, -g.angle}) {
        const cv::Point2d half = 0.5 * g.opening * cv::Point2d(std::cos(angle), -std::sin(angle));
        const int off = !on_object(g.centre + half) + !on_object(g.centre - half);
        (angle == g.angle ? off_stated : off_mirrored) += off;
      }
      fingers += 2;
    }
  }
  const double stated = static_cast<double>(off_stated) / fingers;
  const double mirrored = static_cast<double>(off_mirrored) / fingers;
  RecordProperty("fingers_off_object_stated", std::to_string(stated));
  RecordProperty("fingers_off_object_mirrored", std::to_string(mirrored));
  std::cerr << "fingers off the object: stated " << stated << ", mirrored " << mirrored
            << "; centres on it " << static_cast<double>(centres_on) / (fingers / 2) << "\n";
  EXPECT_GT(stated, 0.8);
  EXPECT_GT(stated, mirrored + 0.2);
  EXPECT_GT(static_cast<double>(centres_on) / (fingers / 2), 0.8);
}

TEST(RealJacquard, OverlayOfRealGraspsIsWrittenToTheTestOutput) {
  const fs::path root = testing::shared_jacquard_dir();
  if (root.empty()) GTEST_SKIP() << "shared Jacquard samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root);
  std::vector<cv::Mat> tiles;
  std::set<std::string> shown;
  for (const Sample& s : d.samples()) {
    if (!shown.insert(s.folder).second) continue;
    cv::Mat tile;
    cv::resize(grasp::draw_grasps(load_image(s), s.positives, {}), tile, {512, 512}, 0, 0,
               cv::INTER_AREA);
    tiles.push_back(tile);
  }
  while (tiles.size() % 4 != 0) tiles.emplace_back(512, 512, CV_8UC3, cv::Scalar::all(255));
  std::vector<cv::Mat> rows;
  for (std::size_t i = 0; i < tiles.size(); i += 4) {
    cv::Mat row;
    cv::hconcat(std::vector<cv::Mat>(tiles.begin() + i, tiles.begin() + i + 4), row);
    rows.push_back(row);
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  const fs::path out = fs::path(VQG_BINARY_DIR) / "tests" / "output" / "jacquard_grasps.png";
  fs::create_directories(out.parent_path());
  ASSERT_TRUE(cv::imwrite(out.string(), sheet));
  EXPECT_EQ(png_size(out), cv::Size(2048, 1024));
  std::cerr << "overlay: " << out << "\n";
}

}  // namespace vqgrasp::data
