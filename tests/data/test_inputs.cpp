// Network inputs: normalisation as GGCNN, channel layouts (rgb, depth, rgbd with depth first), and
// one prepared sample end to end (labelled with targets, unlabelled with the image only).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "temp_dir.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/data/sample_prep.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {

TEST(Inputs, KindsAndChannels) {
  EXPECT_EQ(input_channels(InputKind::kRgb), 3);
  EXPECT_EQ(input_channels(InputKind::kDepth), 1);
  EXPECT_EQ(input_channels(InputKind::kRgbd), 4);
  for (InputKind k : {InputKind::kRgb, InputKind::kDepth, InputKind::kRgbd})
    EXPECT_EQ(parse_input_kind(to_string(k)), k);
  EXPECT_THROW(parse_input_kind("rgbdx"), ValueError);
}

TEST(Inputs, RgbIsScaledToUnitAndCentredOverAllChannels) {
  cv::Mat bgr(4, 5, CV_8UC3, cv::Scalar(0, 51, 255));  // B = 0, G = 0.2, R = 1
  const cv::Mat rgb = normalise_rgb(bgr);
  ASSERT_EQ(rgb.type(), CV_32FC3);
  const float mean = (1.0f + 0.2f + 0.0f) / 3;
  const cv::Vec3f px = rgb.at<cv::Vec3f>(2, 3);
  EXPECT_NEAR(px[0], 1.0f - mean, 1e-6);  // R first
  EXPECT_NEAR(px[1], 0.2f - mean, 1e-6);
  EXPECT_NEAR(px[2], 0.0f - mean, 1e-6);
}

TEST(Inputs, DepthIsCentredAndClipped) {
  cv::Mat depth(2, 2, CV_32FC1);
  depth.at<float>(0, 0) = 0.5f;
  depth.at<float>(0, 1) = 0.7f;
  depth.at<float>(1, 0) = 0.9f;
  depth.at<float>(1, 1) = 5.9f;  // mean 2.0
  const cv::Mat n = normalise_depth(depth);
  EXPECT_FLOAT_EQ(n.at<float>(0, 0), -1.0f);
  EXPECT_NEAR(n.at<float>(1, 0), -1.0f, 1e-6);
  EXPECT_FLOAT_EQ(n.at<float>(1, 1), 1.0f);
  depth.setTo(0.6f);
  depth.at<float>(0, 0) = 0.2f;  // mean 0.5
  EXPECT_NEAR(normalise_depth(depth).at<float>(0, 1), 0.1f, 1e-6);
}

TEST(Inputs, PlanesPutDepthFirstInRgbd) {
  const cv::Mat rgb(2, 3, CV_32FC3, cv::Scalar(1, 2, 3));
  const cv::Mat depth(2, 3, CV_32FC1, cv::Scalar(9));
  std::vector<float> out(4 * 6, -1.0f);
  write_planes(InputKind::kRgbd, rgb, depth, out.data());
  EXPECT_EQ(out[0], 9.0f);
  EXPECT_EQ(out[5], 9.0f);
  EXPECT_EQ(out[6], 1.0f);
  EXPECT_EQ(out[12], 2.0f);
  EXPECT_EQ(out[23], 3.0f);
  std::vector<float> only(6, -1.0f);
  write_planes(InputKind::kDepth, {}, depth, only.data());
  EXPECT_EQ(only[5], 9.0f);
}

TEST(SamplePrep, LabelledSampleHasTargetsOnTheGraspsAndUnlabelledOnlyTheImage) {
  testing::TempDir dir;
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::rectangle(image, cv::Rect(400, 300, 60, 40), cv::Scalar(0, 0, 255), cv::FILLED);
  ASSERT_TRUE(cv::imwrite((dir.path() / "pcd0100r.png").string(), image));
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.8f));
  ASSERT_TRUE(cv::imwrite((dir.path() / "pcd0100d.tiff").string(), depth));
  write_rectangle_file(dir.path() / "pcd0100cpos.txt",
                       {grasp::Grasp{{430, 320}, 0.0, 60, 20}.as_rectangle()});
  const GraspDataset d(dir.path());
  SampleOptions options;
  options.input = InputKind::kRgbd;
  options.crop.crop_size = 200;
  Generator rng(1);
  const PreparedSample s = prepare_sample(d[0], options, true, rng);
  ASSERT_EQ(s.input.size(), 4u * 200 * 200);
  EXPECT_TRUE(s.labelled);
  ASSERT_EQ(s.positives.size(), 1u);
  // The crop is centred on the grasp: its centre (430, 320) lands at the window's centre.
  EXPECT_NEAR(s.positives[0].centre().x, 100, 1.0);
  EXPECT_NEAR(s.positives[0].centre().y, 100, 1.0);
  EXPECT_EQ(s.targets.quality.at<float>(100, 100), 1.0f);
  EXPECT_NEAR(s.targets.width.at<float>(100, 100), 60 / 150.0, 1e-6);
  EXPECT_EQ(s.input[100 * 200 + 100], 0.0f);  // constant depth, centred
  // Red (R plane, second) is above the mean inside the object, below it outside.
  EXPECT_GT(s.input[200 * 200 + 100 * 200 + 100], 0.0f);
  EXPECT_LT(s.input[200 * 200 + 10 * 200 + 10], s.input[200 * 200 + 100 * 200 + 100]);

  const PreparedSample u = prepare_sample(d[0], options, false, rng);
  EXPECT_FALSE(u.labelled);
  EXPECT_TRUE(u.positives.empty());
  EXPECT_TRUE(u.targets.quality.empty());
  EXPECT_NEAR(u.transform.apply({319.5, 239.5}).x, 99.5, 1e-9);  // centred on the image
}

}  // namespace vqgrasp::data

namespace vqgrasp::data {

TEST(SamplePrep, RealSampleAugmentedKeepsItsGraspsOnTheCrop) {
  const std::filesystem::path root = testing::shared_cornell_dir();
  if (root.empty()) GTEST_SKIP() << "shared Cornell samples not found under " VQG_SHARED_DATA_DIR;
  const GraspDataset d(root / "01");
  SampleOptions options;
  options.crop.random_rotate = true;
  options.crop.random_zoom = true;
  Generator rng(5);
  for (std::size_t i : {std::size_t{0}, std::size_t{11}}) {  // pcd0100 and pcd0132 (NaN rows)
    const PreparedSample s = prepare_sample(d[i], options, true, rng);
    ASSERT_EQ(s.positives.size(), d[i].positives.size());
    // The grasps' mean centre stays at the middle of the 300 x 300 crop whatever the augmentation.
    const cv::Point2d c = grasp::mean_centre(s.positives);
    EXPECT_NEAR(c.x, 149.5, 2.0) << d[i].id;
    EXPECT_NEAR(c.y, 149.5, 2.0) << d[i].id;
    EXPECT_GT(cv::countNonZero(s.targets.quality), 50) << d[i].id;
    EXPECT_NEAR(s.positives[0].opening(), d[i].positives[0].opening() * s.transform.length_scale(),
                1e-6);
  }
}

}  // namespace vqgrasp::data
