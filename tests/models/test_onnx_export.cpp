// ONNX export checked by a second runtime: GGCNN, GGCNN2 and GR-ConvNet3 (freshly built, and the
// authors' released ones) exported, read by OpenCV's DNN module and run on a real Cornell image,
// give vqgrasp's four maps to 1e-4; the file carries the metadata it was given; a model with an
// op ONNX export does not know is refused, naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/scratch_folder.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/onnx_export.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/models/torch_import.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace fs = std::filesystem;

namespace {
const fs::path kImage = fs::path(VQG_SHARED_DATA_DIR) / "cornell" / "01" / "pcd0100r.png";

// The image's centre, `size` pixels square, scaled to [-0.5, 0.5] as [1, C, size, size]: grey
// for one channel, B, G, R for three, grey then B, G, R for four (where RGB-D has its depth).
Tensor real_input(std::int64_t channels, int size) {
  cv::Mat image = cv::imread(kImage.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << kImage;
  const cv::Rect centre((image.cols - size) / 2, (image.rows - size) / 2, size, size);
  cv::Mat crop = image(centre).clone();
  cv::Mat grey;
  cv::cvtColor(crop, grey, cv::COLOR_BGR2GRAY);
  const int colour_from = channels == 3 ? 0 : 1;  // the first channel of 1 or 4 is grey
  Tensor t = Tensor::zeros({1, channels, size, size});
  for (int c = 0; c < channels; ++c)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const float v = c < colour_from ? grey.at<std::uint8_t>(y, x)
                                        : crop.at<cv::Vec3b>(y, x)[c - colour_from];
        t.data()[(c * size + y) * size + x] = v / 255.0f - 0.5f;
      }
  return t;
}

void expect_opencv_matches(const std::shared_ptr<Model>& model, int size) {
  const std::string name = model->name();
  SCOPED_TRACE(name);
  const Tensor input = real_input(model->input_channels(), size);
  const fs::path file = testing::process_scratch_folder() / (name + ".onnx");
  export_onnx(*model, input.shape(), file, {{"input", "rgb"}});
  nn::NamedTensors ours;
  {
    model->eval();
    autograd::NoGradGuard no_grad;
    ours = model->forward_outputs(input);
  }

  cv::dnn::Net net = cv::dnn::readNetFromONNX(file.string());
  ASSERT_FALSE(net.empty());
  const std::vector<int> dims(input.shape().begin(), input.shape().end());
  cv::Mat blob(static_cast<int>(dims.size()), dims.data(), CV_32F,
               const_cast<float*>(input.data()));
  net.setInput(blob, "input");
  ours.erase(std::remove_if(ours.begin(), ours.end(),
                            [&](const auto& o) { return !model->exports_output(o.first); }),
             ours.end());
  std::vector<cv::String> names;
  for (const auto& [output, t] : ours) names.push_back(output);
  std::vector<cv::Mat> theirs;
  net.forward(theirs, names);
  ASSERT_EQ(theirs.size(), ours.size());
  for (std::size_t k = 0; k < ours.size(); ++k) {
    const Tensor& t = ours[k].second;
    ASSERT_EQ(static_cast<std::int64_t>(theirs[k].total()), t.numel()) << names[k];
    const float* other = theirs[k].ptr<float>();
    double largest = 0, spread = 0;
    for (std::int64_t e = 0; e < t.numel(); ++e) {
      largest = std::max(largest, static_cast<double>(std::fabs(other[e] - t.data()[e])));
      spread = std::max(spread, static_cast<double>(std::fabs(t.data()[e] - t.data()[0])));
    }
    EXPECT_LT(largest, 1e-4) << names[k];
    EXPECT_GT(spread, 1e-3) << names[k] << ": a flat map would match anything flat";
    std::cout << name << " " << names[k] << ": largest difference " << largest << ", spread "
              << spread << "\n";
  }
}
}  // namespace

TEST(OnnxExport, OpenCvRunsGgcnnAsVqgraspDoes) {
  expect_opencv_matches(make_model("ggcnn", "{}", 3), 300);
}

TEST(OnnxExport, OpenCvRunsGgcnn2AsVqgraspDoes) {
  expect_opencv_matches(make_model("ggcnn2", "{}", 3), 224);
}

// The cascades and the VQ-VAE at the paper's sizes (512 codes of 64): the quantizer's
// nearest-code search as a one-hot mask (see VectorQuantizer); the indices must agree exactly.
TEST(OnnxExport, OpenCvRunsTheCascadesAndTheVqvaeAsVqgraspDoes) {
  expect_opencv_matches(make_model("vqvae", "{}", 3), 96);
  expect_opencv_matches(make_model("rggcnn2", "{}", 3), 96);
  expect_opencv_matches(make_model("rggcnn", "{}", 3), 96);
}

TEST(OnnxExport, OpenCvRunsGrConvNet3AsVqgraspDoes) {
  expect_opencv_matches(make_model("grconvnet3", R"({"channels": 8})", 3), 224);
}

// The authors' trained networks (imported from dougsm/ggcnn's and skumra's releases), on the
// image's grey values (and colours): maps with the spread of real predictions.
TEST(OnnxExport, OpenCvRunsDougsmsReleasedNetworksAsVqgraspDoes) {
  const fs::path dougsm = fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "dougsm_ggcnn";
  if (!fs::exists(dougsm)) GTEST_SKIP() << "no released networks under " << dougsm;
  expect_opencv_matches(
      import_torch_checkpoint(dougsm / "ggcnn_epoch_23_cornell_statedict.pt", {"ggcnn", {2, 4}}),
      300);
  expect_opencv_matches(
      import_torch_checkpoint(dougsm / "ggcnn2_epoch_50_cornell_statedict.pt", {"ggcnn2", {2, 4}}),
      300);
  expect_opencv_matches(
      import_torch_checkpoint(fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "skumra_grconvnet" /
                                  "cornell-randsplit-rgbd-grconvnet3-drop1-ch16_epoch_30_iou_0.97",
                              {"grconvnet3", {2, 4}}),
      224);
}

TEST(OnnxExport, TheGraphNamesItsWeightsOutputsAndMetadata) {
  std::shared_ptr<Model> model = make_model("ggcnn2", "{}", 3);
  const io::OnnxModel graph =
      onnx_graph(*model, {1, model->input_channels(), 64, 64}, {{"input_size", "64"}});
  ASSERT_EQ(graph.outputs.size(), 4u);
  EXPECT_EQ(graph.outputs[0].name, "pos");
  EXPECT_EQ(graph.outputs[3].name, "width");
  EXPECT_EQ(graph.outputs[0].shape, (std::vector<std::int64_t>{1, 1, 64, 64}));
  std::size_t weights = 0;
  for (const io::OnnxTensor& t : graph.initializers) weights += t.int64 ? 0 : t.floats.size();
  std::size_t parameters = 0;
  for (const auto& [name, t] : model->named_parameters())
    parameters += static_cast<std::size_t>(t.numel());
  EXPECT_EQ(weights, parameters);  // every weight once
  ASSERT_EQ(graph.metadata.size(), 1u);
  const std::string bytes = io::encode_onnx(graph);
  EXPECT_NE(bytes.find("input_size"), std::string::npos);
}

// ONNX's own checker (python3-onnx, which the test command's set-up installs), with its shape
// inference, accepts every model's export.
TEST(OnnxExport, EveryModelPassesOnnxsChecker) {
  const std::string python = "/usr/bin/python3";
  if (std::system((python + " -c 'import onnx' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "no python3-onnx for " << python;
  std::string files;
  for (const std::string& name : model_names()) {
    std::shared_ptr<Model> model = make_model(name, "{}", 3);
    const fs::path file = testing::process_scratch_folder() / ("checked_" + name + ".onnx");
    export_onnx(*model, {1, model->input_channels(), 64, 64}, file, {{"model", name}});
    files += " '" + file.string() + "'";
  }
  const std::string check = python +
                            " -c 'import sys, onnx\nfor f in sys.argv[1:]: "
                            "onnx.checker.check_model(onnx.load(f), full_check=True)'" +
                            files;
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
}

// A model whose output comes from an op the trace does not know (sigmoid).
class SigmoidModel : public Model {
 public:
  SigmoidModel() : Model("SigmoidModel") {}
  std::string name() const override { return "sigmoid_model"; }
  std::string options_json() const override { return "{}"; }
  std::int64_t input_channels() const override { return 1; }
  nn::NamedTensors forward_outputs(const Tensor& x) override { return {{"out", sigmoid(x)}}; }
};

TEST(OnnxExport, AnOpItDoesNotKnowIsNamed) {
  SigmoidModel model;
  try {
    onnx_graph(model, {1, 1, 8, 8});
    ADD_FAILURE() << "exported sigmoid, which has no traced op";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("output 'out' comes from an op ONNX export does not know"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace vqgrasp::models
