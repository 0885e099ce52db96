// Discovery of Cornell samples (folders, incomplete samples, duplicate ids, order), depth from TIFF
// or point cloud with inpainting, and the counts of the real samples in the shared folder.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>

#include "temp_dir.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
using testing::TempDir;
namespace fs = std::filesystem;

const std::string kRectangle = "1 1 \r\n5 1 \r\n5 3 \r\n1 3\r\n";

void write_png(const fs::path& path) {
  testing::write_flat_png(path, {8, 6});
}

void write_sample(const TempDir& dir, const std::string& folder, const std::string& id) {
  const std::string prefix = folder.empty() ? "pcd" + id : folder + "/pcd" + id;
  write_png(dir.path() / (prefix + "r.png"));
  dir.write(prefix + "cpos.txt", kRectangle);
}

int total(const GraspDataset& d, int Sample::*count) {
  int n = 0;
  for (const Sample& s : d.samples()) n += s.*count;
  return n;
}

std::size_t total_rectangles(const GraspDataset& d, std::vector<grasp::GraspRectangle> Sample::*r) {
  std::size_t n = 0;
  for (const Sample& s : d.samples()) n += (s.*r).size();
  return n;
}
}  // namespace

TEST(CornellDataset, FindsSamplesInTheFolderAndTwoDigitSubfoldersSortedById) {
  TempDir dir;
  write_sample(dir, "02", "0210");
  write_sample(dir, "01", "0105");
  write_sample(dir, "01", "0100");
  write_sample(dir, "", "0003");
  write_sample(dir, "backgrounds", "0500");  // not a two-digit folder: ignored
  write_sample(dir, "1", "0600");
  dir.write("01/pcd0100cneg.txt", kRectangle + kRectangle);
  const GraspDataset d(dir.path());
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].id, "0003");
  EXPECT_EQ(d[0].folder, "");
  EXPECT_EQ(d[1].id, "0100");
  EXPECT_EQ(d[1].folder, "01");
  EXPECT_EQ(d[1].negatives.size(), 2u);
  EXPECT_TRUE(d[2].files.negative.empty());
  EXPECT_EQ(d[3].id, "0210");
  EXPECT_EQ(d[3].folder, "02");
  EXPECT_EQ(d[3].positives.size(), 1u);
  EXPECT_TRUE(d.incomplete().empty());
}

TEST(CornellDataset, IncompleteSamplesAreCountedNotLoaded) {
  TempDir dir;
  write_sample(dir, "01", "0100");
  dir.write("01/pcd0101cpos.txt", kRectangle);    // no image
  write_png(dir.path() / "01" / "pcd0102r.png");  // no rectangles
  dir.write("01/pcd0103cneg.txt", kRectangle);    // neither
  const GraspDataset d(dir.path());
  EXPECT_EQ(d.size(), 1u);
  ASSERT_EQ(d.incomplete().size(), 3u);
  EXPECT_EQ(d.incomplete()[0].id, "0101");
  EXPECT_EQ(d.incomplete()[0].missing, "r.png");
  EXPECT_EQ(d.incomplete()[1].missing, "cpos.txt");
  EXPECT_EQ(d.incomplete()[2].missing, "r.png, cpos.txt");
  EXPECT_EQ(d.incomplete()[2].folder, "01");
}

// An image still to be labelled (its picture, no cpos.txt) is a sample without rectangles beside
// the dataset, with every file it has; an id without a picture is not.
TEST(CornellDataset, ImagesWithoutLabelsAreListedAsUnlabelledSamples) {
  TempDir dir;
  write_sample(dir, "01", "0100");
  write_png(dir.path() / "01" / "pcd0104r.png");
  dir.write("01/pcd0104cneg.txt", kRectangle);
  write_png(dir.path() / "01" / "pcd0104d.tiff");
  write_png(dir.path() / "pcd0102r.png");
  dir.write("01/pcd0103cpos.txt", kRectangle);  // no image: incomplete only
  const GraspDataset d(dir.path());
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.incomplete().size(), 3u);
  ASSERT_EQ(d.unlabelled().size(), 2u);
  const Sample& top = d.unlabelled()[0];
  EXPECT_EQ(top.id, "0102");
  EXPECT_EQ(top.folder, "");
  EXPECT_EQ(top.name, "pcd0102");
  EXPECT_EQ(top.files.rgb, dir.path() / "pcd0102r.png");
  EXPECT_TRUE(top.files.positive.empty());
  const Sample& sub = d.unlabelled()[1];
  EXPECT_EQ(sub.id, "0104");
  EXPECT_EQ(sub.folder, "01");
  EXPECT_EQ(sub.files.depth, dir.path() / "01" / "pcd0104d.tiff");
  EXPECT_EQ(sub.files.negative, dir.path() / "01" / "pcd0104cneg.txt");
  EXPECT_TRUE(sub.positives.empty());
  EXPECT_TRUE(sub.negatives.empty());  // a label of an image that has none yet is not read
  EXPECT_EQ(sub.framing, Framing::kAboutGrasps);
}

TEST(CornellDataset, DuplicateIdIsAnErrorNamingBothFiles) {
  TempDir dir;
  write_sample(dir, "01", "0100");
  write_sample(dir, "02", "0100");
  try {
    GraspDataset d(dir.path());
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("duplicate"), std::string::npos) << what;
    EXPECT_NE(what.find("01/pcd0100"), std::string::npos) << what;
    EXPECT_NE(what.find("02/pcd0100"), std::string::npos) << what;
  }
}

TEST(CornellDataset, MalformedRectangleFileAndMissingFolderAreErrors) {
  TempDir dir;
  write_sample(dir, "01", "0100");
  dir.write("01/pcd0100cneg.txt", "1 1\n2 2\n");
  EXPECT_THROW(GraspDataset{dir.path()}, FileError);
  EXPECT_THROW(GraspDataset{dir.path() / "nothing"}, FileError);
}

TEST(Depth, PointCloudGivesRangeInMetresAtTheIndexedPixel) {
  TempDir dir;
  // A 4x3 image: points at pixel index 0 (row 0, col 0) and 6 (row 1, col 2).
  const auto path = dir.write("pcd0001.txt",
                              "# .PCD v.7 - Point Cloud Data file format\r\n"
                              "FIELDS x y z rgb index\r\nSIZE 4 4 4 4 4\r\nCOUNT 1 1 1 1 1\r\n"
                              "POINTS 2\r\nDATA ascii\r\n"
                              "300 400 1200 4.2108e+06 0 \r\n-30 40 0 4.2108e+06 6\r\n");
  const cv::Mat depth = read_point_cloud_depth(path, {4, 3});
  ASSERT_EQ(depth.size(), cv::Size(4, 3));
  EXPECT_NEAR(depth.at<float>(0, 0), 1.3, 1e-6);
  EXPECT_NEAR(depth.at<float>(1, 2), 0.05, 1e-6);
  EXPECT_EQ(depth.at<float>(2, 3), 0.0f);
  const auto bad = dir.write("pcd0002.txt", "DATA ascii\n1 2 3 4 12\n");
  try {
    read_point_cloud_depth(bad, {4, 3});
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(Depth, InpaintingFillsHolesAndKeepsTheRest) {
  cv::Mat depth(20, 30, CV_32FC1, cv::Scalar(0.7f));
  depth(cv::Rect(10, 5, 4, 3)).setTo(0.0f);
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(19, 29) = 0.0f;
  const cv::Mat filled = inpaint_depth(depth);
  double lo = 0, hi = 0;
  cv::minMaxLoc(filled, &lo, &hi);
  EXPECT_NEAR(lo, 0.7, 1e-4);
  EXPECT_NEAR(hi, 0.7, 1e-4);
  const cv::Mat whole(5, 5, CV_32FC1, cv::Scalar(0.4f));
  EXPECT_EQ(cv::countNonZero(inpaint_depth(whole) != whole), 0);
}

TEST(Depth, SampleDepthFromPointCloudWhenNoTiffAndErrorWithNeither) {
  TempDir dir;
  write_sample(dir, "01", "0100");
  write_sample(dir, "01", "0101");
  dir.write("01/pcd0100.txt", "DATA ascii\n0 0 500 0 0\n0 0 500 0 47\n");
  const GraspDataset d(dir.path());
  const cv::Mat depth = load_depth(d[0]);
  ASSERT_EQ(depth.size(), cv::Size(8, 6));
  EXPECT_NEAR(depth.at<float>(3, 4), 0.5, 1e-3);  // an inpainted hole between the two points
  EXPECT_THROW(load_depth(d[1]), FileError);
  EXPECT_EQ(load_image(d[1]).type(), CV_8UC3);
}

TEST(RealCornell, FolderOneCountsMatchSources) {
  const fs::path root = testing::shared_cornell_dir();
  if (root.empty()) GTEST_SKIP() << "shared Cornell samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root / "01");
  EXPECT_EQ(d.size(), 20u);
  EXPECT_EQ(total_rectangles(d, &Sample::positives), 92u);
  EXPECT_EQ(total_rectangles(d, &Sample::negatives), 55u);
  EXPECT_EQ(total(d, &Sample::dropped_nan_positive), 3);
  EXPECT_EQ(total(d, &Sample::dropped_nan_negative), 0);
  EXPECT_TRUE(d.incomplete().empty());
  for (const Sample& s : d.samples()) {
    const int expected_dropped = s.id == "0132" ? 2 : s.id == "0165" ? 1 : 0;
    EXPECT_EQ(s.dropped_nan_positive, expected_dropped) << s.id;
    EXPECT_EQ(s.negatives.empty(), s.id == "0154") << s.id;
  }
  // The whole folder (01 plus the ignored backgrounds/ and variants/) gives the same samples.
  const GraspDataset whole(root);
  EXPECT_EQ(whole.size(), 20u);
  EXPECT_EQ(whole[0].folder, "01");
}

TEST(RealCornell, NanRowsDroppedEqualTheCleanedVariant) {
  const fs::path root = testing::shared_cornell_dir();
  if (root.empty()) GTEST_SKIP() << "shared Cornell samples not found under " VQG_SHARED_DATA_DIR;
  const RectangleFile original = read_rectangle_file(root / "01" / "pcd0132cpos.txt");
  const RectangleFile cleaned =
      read_rectangle_file(root / "variants" / "yoon-dongmin_cleaned" / "pcd0132cpos.txt");
  EXPECT_EQ(cleaned.dropped_nan, 0);
  ASSERT_EQ(original.rectangles.size(), cleaned.rectangles.size());
  for (std::size_t i = 0; i < cleaned.rectangles.size(); ++i)
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(original.rectangles[i].corner(k), cleaned.rectangles[i].corner(k));
}

TEST(RealCornell, ImagesAndDepthLoad) {
  const fs::path root = testing::shared_cornell_dir();
  if (root.empty()) GTEST_SKIP() << "shared Cornell samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root / "01");
  const cv::Mat image = load_image(d[0]);
  const cv::Mat depth = load_depth(d[0]);
  EXPECT_EQ(image.size(), cv::Size(640, 480));
  ASSERT_EQ(depth.size(), cv::Size(640, 480));
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_GT(lo, 0.0);  // metres, no holes left
  EXPECT_LT(hi, 3.0);
  EXPECT_EQ(cv::countNonZero(depth != depth), 0);  // no NaN
}

}  // namespace vqgrasp::data
