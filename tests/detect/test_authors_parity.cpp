// Parity with the authors' own code, not with a re-implementation: dougsm/ggcnn's released GG-CNN
// and GG-CNN2 and skumra's GR-ConvNet3, imported without PyTorch, against what those projects'
// evaluation scripts give on the 100 real images of cornell_real/01 (fixtures written by
// benchmarks/peer/authors_parity.py from the authors' checkouts). With the authors' protocol
// (their crop centre, their rounded ground truth, rasterised IoU) every image's crop, top grasp
// and success must be theirs; on pcd0117 the network input and the post-processed Q, angle and
// width maps must be theirs to 1e-4 (the width in the network's unit,
// the opening over the width scale).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/data/sample.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/grasp/post_process.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/torch_import.hpp"

namespace vqgrasp::detect {
namespace {
namespace fs = std::filesystem;
const fs::path kFixtures = fs::path(VQG_FIXTURE_DIR) / "authors";
const fs::path kPretrained = fs::path(VQG_SHARED_DATA_DIR) / "pretrained";
const fs::path kFolder = fs::path(VQG_SHARED_DATA_DIR) / "cornell_real" / "01";

struct Network {
  std::string name;  ///< the fixtures' and the registry's name
  fs::path weights;
  data::SampleOptions preprocessing;
};

std::vector<Network> networks() {
  return {{"ggcnn", kPretrained / "dougsm_ggcnn" / "ggcnn_epoch_23_cornell_statedict.pt",
           data::dougsm_ggcnn_preprocessing()},
          {"ggcnn2", kPretrained / "dougsm_ggcnn" / "ggcnn2_epoch_50_cornell_statedict.pt",
           data::dougsm_ggcnn_preprocessing()},
          {"grconvnet3",
           kPretrained / "skumra_grconvnet" /
               "cornell-randsplit-rgbd-grconvnet3-drop1-ch16_epoch_30_iou_0.97",
           data::skumra_grconvnet_preprocessing()}};
}

GraspDetector detector_of(const Network& n) {
  DetectorOptions o;
  o.crop_size = n.preprocessing.crop.crop_size;
  o.input_size = n.preprocessing.crop.output_size;
  o.window = WindowPlacement::kRoundedCorners;
  return GraspDetector(models::import_torch_checkpoint(n.weights, {n.name, {2, 4}}), o);
}

grasp::MetricOptions authors_metric() {
  grasp::MetricOptions o;
  o.iou_method = grasp::IouMethod::kRasterised;
  o.round_truths = true;
  return o;
}

const data::Sample& sample_named(const data::GraspDataset& dataset, const std::string& id) {
  for (const data::Sample& s : dataset.samples())
    if (s.name == id) return s;
  throw std::runtime_error("no sample " + id);
}

// A post-processed map [H, W], as the fixtures hold them.
Tensor as_tensor(const cv::Mat& m) {
  Tensor t = Tensor::empty({m.rows, m.cols});
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) t.data()[y * m.cols + x] = m.at<float>(y, x);
  return t;
}

// A raw map [1, 1, H, W] as an image.
cv::Mat as_mat(const Tensor& t) {
  cv::Mat m(static_cast<int>(t.size(2)), static_cast<int>(t.size(3)), CV_32F);
  std::copy(t.data(), t.data() + t.numel(), m.ptr<float>());
  return m;
}

// The largest |a - b| over the elements (the shapes must agree).
double largest_difference(const Tensor& a, const Tensor& b, const std::string& what) {
  EXPECT_EQ(a.shape(), b.shape()) << what;
  if (a.shape() != b.shape()) return INFINITY;
  double largest = 0;
  for (std::int64_t i = 0; i < a.numel(); ++i)
    largest = std::max(largest, static_cast<double>(std::fabs(a.data()[i] - b.data()[i])));
  return largest;
}
}  // namespace

TEST(AuthorsParity, EveryImagesCropTopGraspAndSuccessAreTheAuthors) {
  if (!fs::exists(kPretrained) || !fs::exists(kFolder)) GTEST_SKIP() << "no released networks";
  const data::GraspDataset dataset(kFolder);
  for (const Network& n : networks()) {
    SCOPED_TRACE(n.name);
    std::ifstream file(kFixtures / (n.name + "_results.json"));
    ASSERT_TRUE(file) << kFixtures;
    const nlohmann::json authors = nlohmann::json::parse(file);
    ASSERT_EQ(authors["per_image"].size(), 100u);
    const GraspDetector detector = detector_of(n);
    int successes = 0, same_iou = 0, with_grasp = 0;
    for (const nlohmann::json& theirs : authors["per_image"]) {
      const std::string id = theirs["id"];
      SCOPED_TRACE(id);
      const data::Sample& sample = sample_named(dataset, id);
      const cv::Mat image = data::load_image(sample);
      const cv::Mat depth = data::load_depth(sample);
      const Detection d =
          detector.detect_at(image, depth, grasp::rounded_corner_centre(sample.positives));
      // The same window: image -> maps is the shift by the crop's corner.
      EXPECT_EQ(d.image_to_maps(0, 2), -theirs["crop"]["left"].get<double>());
      EXPECT_EQ(d.image_to_maps(1, 2), -theirs["crop"]["top"].get<double>());
      // The same top grasp, in the crop's pixels, or none where the authors' Q map has no
      // peak above the threshold.
      const nlohmann::json& top = theirs["grasp"];
      ASSERT_EQ(d.grasps.empty(), top.is_null());
      if (!top.is_null()) {
        const grasp::Grasp& g = d.grasps[0].grasp;
        EXPECT_EQ(g.centre.x + d.image_to_maps(0, 2), top["col"].get<double>());
        EXPECT_EQ(g.centre.y + d.image_to_maps(1, 2), top["row"].get<double>());
        EXPECT_NEAR(g.angle, top["angle"].get<double>(), 1e-4);
        EXPECT_NEAR(g.opening, top["length"].get<double>(), 1e-3);
        EXPECT_NEAR(d.grasps[0].quality, top["quality"].get<double>(), 1e-4);
      }
      // The same verdict and IoU.
      std::vector<grasp::GraspRectangle> predicted;
      for (const grasp::DetectedGrasp& p : d.grasps) predicted.push_back(p.grasp.as_rectangle());
      const grasp::ImageScore score =
          grasp::score_image(predicted, sample.positives, authors_metric());
      EXPECT_EQ(score.success, theirs["success"].get<bool>());
      // The IoU to the pixel: the grasp's corners come from vqgrasp's angle and opening (in
      // double), the authors' from float32 maps, so a pixel centre within 1e-5 of an edge can
      // fall on the other side.
      if (!top.is_null()) {
        const double gap = std::fabs(score.best_iou - theirs["max_iou"].get<double>());
        EXPECT_LT(gap, 0.005);
        same_iou += gap < 1e-9;
        ++with_grasp;
      }
      successes += score.success;
    }
    EXPECT_EQ(successes, authors["successes"].get<int>());
    EXPECT_GE(same_iou, with_grasp - 2);  // one image of GG-CNN2's 72 differs here, by 0.0004
    std::cout << n.name << ": " << successes << " of 100 as the authors' code, the same IoU on "
              << same_iou << " of the " << with_grasp << " images with a grasp\n";
  }
}

TEST(AuthorsParity, InputAndPostProcessedMapsAreTheAuthors) {
  if (!fs::exists(kPretrained) || !fs::exists(kFolder)) GTEST_SKIP() << "no released networks";
  const data::GraspDataset dataset(kFolder);
  const data::Sample& sample = sample_named(dataset, "pcd0117");
  const cv::Mat image = data::load_image(sample);
  const cv::Mat depth = data::load_depth(sample);
  const cv::Point2d centre = grasp::rounded_corner_centre(sample.positives);
  for (const Network& n : networks()) {
    SCOPED_TRACE(n.name);
    const io::SafetensorsContents f =
        io::load_safetensors(kFixtures / (n.name + "_maps.safetensors"));
    const auto theirs = [&](const std::string& key) {
      const Tensor t = f.find("pcd0117/" + key);
      EXPECT_TRUE(t.defined()) << key;
      return t;
    };
    const GraspDetector detector = detector_of(n);
    // The input vqgrasp prepares is theirs.
    const double input =
        largest_difference(detector.input_at(image, depth, centre), theirs("input"), "input");
    EXPECT_LT(input, 1e-5);
    // The network and post-processing on their input, and the whole detector on the image,
    // give their Q, angle and width maps.
    auto model = models::import_torch_checkpoint(n.weights, {n.name, {2, 4}});
    model->eval();
    autograd::NoGradGuard no_grad;
    const grasp::NetworkMaps<Tensor> raw = model->forward(theirs("input"));
    const grasp::DetectionMaps ours = grasp::post_process(
        {as_mat(raw.quality), as_mat(raw.cos2), as_mat(raw.sin2), as_mat(raw.width)});
    const Detection d = detector.detect_at(image, depth, centre);
    double post = 0, whole = 0;
    const double width_scale = grasp::PostProcessOptions().width_scale;
    for (auto [mine, detected, key] : {std::tuple{ours.quality, d.maps.quality, "q"},
                                       std::tuple{ours.angle, d.maps.angle, "angle"},
                                       std::tuple{ours.width, d.maps.width, "width"}}) {
      Tensor expected = theirs(key);
      if (std::string(key) == "width") {
        mine = mine / width_scale;
        detected = detected / width_scale;
        expected = mul(expected, static_cast<float>(1.0 / width_scale));
      }
      post = std::max(post, largest_difference(as_tensor(mine), expected, key));
      whole = std::max(whole, largest_difference(as_tensor(detected), expected, key));
    }
    EXPECT_LT(post, 1e-4);
    EXPECT_LT(whole, 1e-4);
    std::cout << n.name << " pcd0117: input " << input << ", maps from their input " << post
              << ", from the image " << whole << " (largest differences)\n";
  }
}

}  // namespace vqgrasp::detect
