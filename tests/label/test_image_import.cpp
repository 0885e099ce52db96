// The import of plain images into Cornell's layout: files, depth in metres, sources.txt, the
// Cornell reader's view of the result (unlabelled images), and its refusals.
#include <gtest/gtest.h>

#include <fstream>

#include "label_folder.hpp"
#include "support/scratch_folder.hpp"
#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/label/label_store.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path dir = testing::process_scratch_folder() / name;
  fs::remove_all(dir);
  return dir;
}

TEST(ImageImport, WritesCornellsLayoutThatTheReaderReads) {
  const fs::path plain = fresh("plain"), cornell = fresh("cornell");
  fs::create_directories(plain);
  cv::imwrite((plain / "b.jpg").string(), testing::bar_picture(0));
  cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(90));
  cv::imwrite((plain / "a.png").string(), grey);
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(812));
  depth.at<std::uint16_t>(5, 7) = 0;  // a hole
  cv::imwrite((plain / "a_depth.png").string(), depth);
  cv::Mat metres(480, 640, CV_32FC1, cv::Scalar(0.5f));
  cv::imwrite((plain / "b-depth.tiff").string(), metres);

  const std::vector<label::ImportedImage> imported = label::import_plain_images(plain, cornell);
  ASSERT_EQ(imported.size(), 2u);
  EXPECT_EQ(imported[0].name, "pcd0100");
  EXPECT_EQ(imported[0].colour.filename(), "a.png");
  EXPECT_EQ(imported[0].depth.filename(), "a_depth.png");
  EXPECT_EQ(imported[1].depth.filename(), "b-depth.tiff");

  const cv::Mat rgb = cv::imread((cornell / "01" / "pcd0100r.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(10, 10), cv::Vec3b(90, 90, 90));
  const cv::Mat d = data::read_depth_tiff(cornell / "01" / "pcd0100d.tiff");
  EXPECT_FLOAT_EQ(d.at<float>(100, 100), 0.812f);
  EXPECT_EQ(d.at<float>(5, 7), 0.0f);
  EXPECT_FLOAT_EQ(data::read_depth_tiff(cornell / "01" / "pcd0101d.tiff").at<float>(0, 0), 0.5f);

  std::ifstream sources(cornell / "sources.txt");
  std::string first;
  std::getline(sources, first);
  EXPECT_EQ(first, "pcd0100 a.png a_depth.png");

  // Unlabelled to the Cornell reader (no cpos.txt), and listed by the label store.
  const data::DatasetContents contents = data::read_cornell_folder(cornell);
  EXPECT_TRUE(contents.samples.empty());
  ASSERT_EQ(contents.incomplete.size(), 2u);
  EXPECT_EQ(contents.incomplete[0].missing, "cpos.txt");
  const label::LabelStore store(cornell);
  ASSERT_EQ(store.images().size(), 2u);
  EXPECT_FALSE(store.labels("pcd0101").labelled);
  EXPECT_TRUE(store.has_depth("pcd0101"));
}

TEST(ImageImport, RefusesWhatItCannotImport) {
  const fs::path plain = fresh("plain_bad");
  fs::create_directories(plain);
  const auto expect_refused = [&](const std::string& says) {
    const fs::path out = fresh("out_bad");
    try {
      label::import_plain_images(plain, out);
      ADD_FAILURE() << "imported; expected: " << says;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  expect_refused("holds no colour image");
  cv::imwrite((plain / "x.png").string(), testing::bar_picture(0));
  cv::imwrite((plain / "y_depth.png").string(), cv::Mat(480, 640, CV_16UC1, cv::Scalar(1)));
  expect_refused("a depth image without its colour image y");
  fs::remove(plain / "y_depth.png");
  cv::imwrite((plain / "x_depth.png").string(), cv::Mat(240, 320, CV_16UC1, cv::Scalar(1)));
  expect_refused("the depth image is 320x240, its colour image 640x480");
  cv::imwrite((plain / "x_depth.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(1)));
  expect_refused("one channel of 16-bit integers or 32-bit floats");
  fs::remove(plain / "x_depth.png");
  const fs::path taken = fresh("taken");
  fs::create_directories(taken);
  std::ofstream(taken / "keep.txt") << "x";
  EXPECT_THROW(label::import_plain_images(plain, taken), FileError);
  EXPECT_TRUE(fs::exists(taken / "keep.txt"));
  label::ImportOptions zero;
  zero.depth_scale = 0;
  EXPECT_THROW(label::import_plain_images(plain, fresh("zero"), zero), ValueError);
}

}  // namespace
}  // namespace vqgrasp
