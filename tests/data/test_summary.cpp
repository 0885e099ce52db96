// cornell_info's report, built by the library: the summary of a small dataset written to a
// temporary folder (two complete samples, one without its image), as JSON and as text.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "temp_dir.hpp"
#include "vqgrasp/data/summary.hpp"

namespace vqgrasp::data {
namespace {
namespace fs = std::filesystem;

class SummaryReport : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.path() / "01");
    for (const std::string id : {"0100", "0101"}) {
      ASSERT_TRUE(cv::imwrite((dir_.path() / "01" / ("pcd" + id + "r.png")).string(),
                              cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30))));
      dir_.write("01/pcd" + id + "cpos.txt", "1 1\n5 1\n5 3\n1 3\n");
    }
    dir_.write("01/pcd0102cpos.txt", "1 1\n5 1\n5 3\n1 3\n");  // no image: incomplete
  }
  testing::TempDir dir_;
};

TEST_F(SummaryReport, JsonHasTheCountsSpreadsAndIncompleteSamples) {
  const GraspDataset dataset(dir_.path());
  const nlohmann::json j = nlohmann::json::parse(summary_json(dataset, summarise(dataset)));
  EXPECT_EQ(j["path"], dir_.path().string());
  EXPECT_EQ(j["total"]["images"], 2);
  EXPECT_EQ(j["total"]["positive"], 2);
  EXPECT_EQ(j["total"]["incomplete"], 1);
  EXPECT_EQ(j["folders"]["01"]["images"], 2);
  EXPECT_EQ(j["image_sizes"]["8x6"], 2);
  EXPECT_EQ(j["opening_px"]["n"], 2);
  EXPECT_DOUBLE_EQ(j["opening_px"]["mean"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["jaw_px"]["max"].get<double>(), 2.0);
  EXPECT_EQ(j["angle_histogram_30deg_from_-90"].size(), 6u);
  ASSERT_EQ(j["incomplete_samples"].size(), 1u);
  EXPECT_EQ(j["incomplete_samples"][0]["id"], "0102");
  EXPECT_EQ(j["incomplete_samples"][0]["folder"], "01");
}

TEST_F(SummaryReport, TextHasATableAndOneLinePerSpread) {
  const GraspDataset dataset(dir_.path());
  const std::string text = summary_text(dataset, summarise(dataset));
  EXPECT_EQ(text.rfind(dir_.path().string() + "\nfolder   images  positive", 0), 0u) << text;
  EXPECT_NE(text.find("\n01            2         2         0"), std::string::npos) << text;
  EXPECT_NE(text.find("\ntotal         2"), std::string::npos) << text;
  EXPECT_NE(text.find("\nimage sizes: 8x6 x2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nopening: min 4.0, mean 4.0, max 4.0, stddev 0.0 px (n = 2)\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nincomplete: 01/pcd0102 lacks "), std::string::npos) << text;
}

}  // namespace
}  // namespace vqgrasp::data
