// GraspDetector on a GGCNN2 whose weights come from PyTorch (tests/fixtures/models): grasps come
// back in the image's own coordinates, whichever way the window is chosen; window and input
// sizes come from the checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "support/scratch_folder.hpp"
#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/grasp/affine.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {
namespace {
namespace fs = std::filesystem;

const fs::path kCheckpoint = fs::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";
const fs::path kImage = fs::path(VQG_SHARED_DATA_DIR) / "cornell" / "01" / "pcd0100r.png";

DetectorOptions five_grasps() {
  DetectorOptions options;
  options.peaks.max_peaks = 5;
  return options;
}

class Detector : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kImage)) GTEST_SKIP() << "the real Cornell samples are not at " << kImage;
    image_ = cv::imread(kImage.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image_.empty());
  }
  cv::Mat image_;
  GraspDetector detector_{kCheckpoint, five_grasps()};
};

void expect_same_grasps(const Detection& a, const Detection& b, const cv::Point2d& offset) {
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_NEAR(cv::norm(a.grasps[i].grasp.centre + offset - b.grasps[i].grasp.centre), 0, 1e-6);
    EXPECT_NEAR(a.grasps[i].grasp.angle, b.grasps[i].grasp.angle, 1e-6);
    EXPECT_NEAR(a.grasps[i].grasp.opening, b.grasps[i].grasp.opening, 1e-4);
    EXPECT_NEAR(a.grasps[i].quality, b.grasps[i].quality, 1e-6);
  }
}

}  // namespace

TEST_F(Detector, LoadsTheCheckpointAndFindsGraspsInTheCentreWindow) {
  EXPECT_EQ(detector_.input(), data::InputKind::kRgb);
  EXPECT_EQ(detector_.info().model, "ggcnn2");
  const Detection d = detector_.detect(image_);
  EXPECT_EQ(d.maps.quality.size(), cv::Size(300, 300));
  ASSERT_FALSE(d.grasps.empty());
  EXPECT_LE(d.grasps.size(), 5u);
  for (std::size_t i = 0; i < d.grasps.size(); ++i) {
    const grasp::Grasp& g = d.grasps[i].grasp;
    // The centre window of a 640 x 480 image is [169.5, 469.5] x [89.5, 389.5].
    EXPECT_GT(g.centre.x, 169.5 + 20);
    EXPECT_LT(g.centre.x, 469.5 - 20);
    EXPECT_GT(g.centre.y, 89.5 + 20);
    EXPECT_LT(g.centre.y, 389.5 - 20);
    EXPECT_GT(d.grasps[i].quality, 0.2);
    EXPECT_DOUBLE_EQ(g.jaw, g.opening / 2);
    // The centre maps back onto the map pixel the quality was read from.
    const cv::Point2d m = grasp::apply_affine(d.image_to_maps, g.centre);
    EXPECT_NEAR(m.x, std::round(m.x), 1e-6);
    EXPECT_NEAR(d.maps.quality.at<float>(cvRound(m.y), cvRound(m.x)), d.grasps[i].quality, 1e-6);
    if (i > 0) {
      EXPECT_LE(d.grasps[i].quality, d.grasps[i - 1].quality);
    }
  }
}

TEST_F(Detector, GraspsMoveWithTheImage) {
  // The same pixels at an offset in a larger canvas, windowed about the moved centre.
  const cv::Point offset(57, 31);
  cv::Mat canvas(700, 800, CV_8UC3, cv::Scalar(90, 90, 90));
  image_.copyTo(canvas(cv::Rect(offset, image_.size())));
  const cv::Point2d centre(330, 250);
  const Detection a = detector_.detect_at(image_, {}, centre);
  const Detection b = detector_.detect_at(canvas, {}, centre + cv::Point2d(offset));
  ASSERT_FALSE(a.grasps.empty());
  expect_same_grasps(a, b, cv::Point2d(offset));
}

TEST_F(Detector, RegionOfInterestChoosesTheWindow) {
  // A 300 x 300 region is the same window as detect_at its centre.
  const Detection a = detector_.detect(image_, {}, cv::Rect2d(150, 100, 300, 300));
  const Detection b = detector_.detect_at(image_, {}, {299.5, 249.5});
  expect_same_grasps(a, b, {0, 0});
  // A smaller region is magnified to the network input: grasps stay inside it, openings shrink.
  const Detection small = detector_.detect(image_, {}, cv::Rect2d(250, 180, 150, 150));
  EXPECT_EQ(small.maps.quality.size(), cv::Size(300, 300));
  for (const grasp::DetectedGrasp& g : small.grasps) {
    EXPECT_GT(g.grasp.centre.x, 250);
    EXPECT_LT(g.grasp.centre.x, 400);
    EXPECT_GT(g.grasp.centre.y, 180);
    EXPECT_LT(g.grasp.centre.y, 330);
  }
  EXPECT_THROW(detector_.detect(image_, {}, cv::Rect2d(0, 0, 0, 10)), ValueError);
}

TEST(DetectorErrors, RefusesModelsWithoutGraspMapsAndMissingDepth) {
  EXPECT_THROW(GraspDetector(fs::path(VQG_FIXTURE_DIR) / "models" / "vqvae_checkpoint.safetensors"),
               ValueError);
  EXPECT_THROW(GraspDetector(fs::path("/nonexistent/model.safetensors")), Error);
  auto depth_model = std::dynamic_pointer_cast<models::GraspModel>(
      models::make_model("ggcnn2", R"({"input_channels": 1})"));
  ASSERT_TRUE(depth_model);
  const GraspDetector detector(depth_model);
  EXPECT_EQ(detector.input(), data::InputKind::kDepth);
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(0));
  EXPECT_THROW(detector.detect(image), ValueError);
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  EXPECT_NO_THROW(detector.detect(image, depth));
}

// A checkpoint that names the crop and input size it was trained with: the detector takes them
// when none is given, refuses a different one, and names the file when the metadata is bad.
TEST(DetectorSizes, ComeFromTheCheckpointUnlessGiven) {
  const fs::path dir = vqgrasp::testing::process_scratch_folder() / "vqgrasp-detector-sizes";
  fs::create_directories(dir);
  const std::shared_ptr<models::Model> model = models::make_model("ggcnn2", "{}");
  const auto save = [&](const std::string& name, const std::string& crop,
                        const std::string& input) {
    models::CheckpointInfo info;
    info.extra["crop_size"] = crop;
    info.extra["input_size"] = input;
    models::save_checkpoint(dir / name, *model, info);
    return dir / name;
  };
  const fs::path trained = save("trained.safetensors", "200", "224");
  const GraspDetector detector(trained);
  EXPECT_EQ(detector.options().crop_size, 200);
  EXPECT_EQ(detector.options().input_size, 224);
  const Detection d = detector.detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 150)));
  EXPECT_EQ(d.maps.quality.size(), cv::Size(224, 224));
  DetectorOptions same;
  same.crop_size = 200;
  EXPECT_NO_THROW(GraspDetector(trained, same));
  DetectorOptions other;
  other.input_size = 300;
  try {
    GraspDetector refused(trained, other);
    ADD_FAILURE() << "a size other than the trained one was taken";
  } catch (const TrainingMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("224"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("300"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GraspDetector(save("bad.safetensors", "2x0", "224")), FileError);
  const GraspDetector plain(  // a model given directly: 300, then the crop side
      std::dynamic_pointer_cast<models::GraspModel>(model));
  EXPECT_EQ(plain.options().crop_size, 300);
  EXPECT_EQ(plain.options().input_size, 300);
  fs::remove_all(dir);
}

// The rest of the preprocessing travels too: the width scale is taken (and a different explicit
// one refused), and so is the width calibration, an input kind that does not fit the model's
// channels or an unknown normalisation is a FileError naming the file, and the metadata training
// writes reads back.
TEST(DetectorPreprocessing, WidthScaleInputKindAndNormalisationComeFromTheCheckpoint) {
  const fs::path dir =
      vqgrasp::testing::process_scratch_folder() / "vqgrasp-detector-preprocessing";
  fs::create_directories(dir);
  const std::shared_ptr<models::Model> model = models::make_model("ggcnn2", "{}");
  data::SampleOptions sample;
  sample.crop.crop_size = 200;
  sample.crop.output_size = 224;
  sample.width_scale = 120;
  const auto save = [&](const std::string& name, const std::string& key, const std::string& value) {
    models::CheckpointInfo info;
    info.extra = data::preprocessing_metadata(sample);
    if (!key.empty()) info.extra[key] = value;
    models::save_checkpoint(dir / name, *model, info);
    return dir / name;
  };
  const fs::path trained = save("trained.safetensors", "", "");
  const data::StoredPreprocessing stored =
      data::read_preprocessing(models::read_checkpoint_info(trained).extra, trained.string());
  ASSERT_TRUE(stored.input && stored.crop_size && stored.input_size && stored.width_scale);
  EXPECT_EQ(*stored.input, data::InputKind::kRgb);
  EXPECT_EQ(*stored.crop_size, 200);
  EXPECT_EQ(*stored.input_size, 224);
  EXPECT_EQ(*stored.width_scale, 120.0);
  EXPECT_EQ(stored.normalisation, std::string(data::kNormalisation));

  const GraspDetector detector(trained);
  EXPECT_EQ(detector.options().post_process.width_scale, 120.0);
  DetectorOptions other;
  other.post_process.width_scale = 150;
  EXPECT_THROW(GraspDetector(trained, other), TrainingMismatch);
  const GraspDetector plain(std::dynamic_pointer_cast<models::GraspModel>(model));
  EXPECT_EQ(plain.options().post_process.width_scale, grasp::kDefaultWidthScale);

  const auto file_error = [&](const fs::path& path, const std::string& expected) {
    try {
      GraspDetector refused(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const FileError& e) {
      EXPECT_EQ(e.path(), path.string());
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  file_error(save("depth.safetensors", "input", "depth"), "input 'depth'");
  file_error(save("kind.safetensors", "input", "infrared"), "infrared");
  file_error(save("norm.safetensors", "normalisation", "imagenet"), "imagenet");
  file_error(save("scale.safetensors", "width_scale", "-3"), "width_scale");
  file_error(save("calibration.safetensors", "width_calibration", "0"), "width_calibration");

  // The width calibration training stores multiplies the width scale; 1 given turns it off, a
  // value given replaces it, a negative one is refused.
  const fs::path calibrated = save("calibrated.safetensors", "width_calibration", "0.625");
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
  const auto width_map = [&](double calibration) {
    DetectorOptions o;
    o.width_calibration = calibration;
    const GraspDetector d(calibrated, o);
    EXPECT_EQ(d.options().post_process.width_scale, 120.0);
    EXPECT_EQ(d.options().width_calibration, calibration == 0 ? 0.625 : calibration);
    return d.detect(image).maps.width;
  };
  const cv::Mat from_file = width_map(0), none = width_map(1), given = width_map(2);
  EXPECT_GT(cv::norm(none, cv::NORM_INF), 0);
  EXPECT_LE(cv::norm(from_file - 0.625 * none, cv::NORM_INF), 1e-6 * cv::norm(none, cv::NORM_INF));
  EXPECT_LE(cv::norm(given - 2 * none, cv::NORM_INF), 1e-6 * cv::norm(none, cv::NORM_INF));
  EXPECT_EQ(GraspDetector(trained).options().width_calibration, 1.0);  // none stored
  DetectorOptions negative;
  negative.width_calibration = -1;
  EXPECT_THROW(GraspDetector(trained, negative), ValueError);
  fs::remove_all(dir);
}

}  // namespace vqgrasp::detect
