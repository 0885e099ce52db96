// dougsm/ggcnn's released GG-CNN and GG-CNN2 and skumra's GR-ConvNet3 imported from their
// PyTorch files without PyTorch: the options read off the shapes (GG-CNN2 as released upsamples
// bilinearly; GR-ConvNet3's 16 channels), every weight and buffer equal to the file's, a forward
// pass of the right shape; a file of another network is refused naming the file and what is
// missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/io/torch_checkpoint.hpp"
#include "vqgrasp/models/ggcnn2.hpp"
#include "vqgrasp/models/grconvnet3.hpp"
#include "vqgrasp/models/torch_import.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
namespace fs = std::filesystem;
const fs::path kDougsm = fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "dougsm_ggcnn";

// Every tensor of the file is the model's tensor of that name, value for value, and the model
// has no other.
void expect_weights_of(const GraspModel& model, const fs::path& file) {
  const io::TorchCheckpoint c = io::read_torch_checkpoint(file);
  const auto state = model.state();
  ASSERT_EQ(state.size(), c.tensors.size());
  for (const auto& named : c.tensors) {
    const auto it = std::find_if(state.begin(), state.end(),
                                 [&](const auto& entry) { return entry.first == named.first; });
    ASSERT_NE(it, state.end()) << named.first;
    EXPECT_EQ(it->second.to_vector(), named.second.to_vector()) << named.first;
  }
}
}  // namespace

TEST(TorchImport, DougsmsReleasedGgcnn2AndGgcnn) {
  if (!fs::exists(kDougsm)) GTEST_SKIP() << "no released networks under " << kDougsm;
  const fs::path g2 = kDougsm / "ggcnn2_epoch_50_cornell_statedict.pt";
  const auto ggcnn2 = import_torch_checkpoint(g2, {"ggcnn2", {2, 4}});
  const auto& options = dynamic_cast<const GGCNN2&>(*ggcnn2).options();
  EXPECT_EQ(options.input_channels, 1);
  EXPECT_EQ(options.filters, (std::array<std::int64_t, 4>{16, 16, 32, 16}));
  EXPECT_EQ(options.upsampling, GGCNN2Upsampling::kBilinear);
  expect_weights_of(*ggcnn2, g2);
  ggcnn2->eval();
  const grasp::NetworkMaps<Tensor> maps = ggcnn2->forward(Tensor::zeros({1, 1, 300, 300}));
  EXPECT_EQ(maps.quality.shape(), (Shape{1, 1, 300, 300}));

  const fs::path g1 = kDougsm / "ggcnn_epoch_23_cornell_statedict.pt";
  const auto ggcnn = import_torch_checkpoint(g1, {"ggcnn", {2, 4}});
  EXPECT_EQ(ggcnn->input_channels(), 1);
  expect_weights_of(*ggcnn, g1);
  // GG-CNN's file is not a GG-CNN2: refused, naming the file.
  try {
    import_torch_checkpoint(g1, {"ggcnn2", {2, 4}});
    ADD_FAILURE() << "GG-CNN's weights imported as a GG-CNN2";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find(g1.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(data::dougsm_ggcnn_preprocessing().input, data::InputKind::kDepth);
  EXPECT_EQ(data::dougsm_ggcnn_preprocessing().crop.crop_size, 300);
}

TEST(TorchImport, SkumrasReleasedGrConvNet3) {
  const fs::path file = fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "skumra_grconvnet" /
                        "cornell-randsplit-rgbd-grconvnet3-drop1-ch16_epoch_30_iou_0.97";
  if (!fs::exists(file)) GTEST_SKIP() << "no released network " << file;
  const auto model = import_torch_checkpoint(file, {"grconvnet3", {2, 4}});
  const auto& options = dynamic_cast<const GRConvNet3&>(*model).options();
  EXPECT_EQ(options.input_channels, 4);
  EXPECT_EQ(options.channels, 16);
  expect_weights_of(*model, file);  // 115 tensors: batch-norm statistics included
  model->eval();
  const grasp::NetworkMaps<Tensor> maps = model->forward(Tensor::zeros({1, 4, 224, 224}));
  EXPECT_EQ(maps.width.shape(), (Shape{1, 1, 224, 224}));
  // Not a GG-CNN2: refused, naming the file and a missing name.
  try {
    import_torch_checkpoint(file, {"ggcnn2", {2, 4}});
    ADD_FAILURE() << "GR-ConvNet3's weights imported as a GG-CNN2";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("features.0.weight"), std::string::npos) << e.what();
  }
  EXPECT_EQ(data::skumra_grconvnet_preprocessing().input, data::InputKind::kRgbd);
  EXPECT_EQ(data::skumra_grconvnet_preprocessing().crop.output_size, 224);
}

TEST(TorchImport, AStateDictOfAnotherNetworkNamesWhatIsMissing) {
  const fs::path other = fs::path(VQG_FIXTURE_DIR) / "torch" / "state_dict_zip.pt";
  try {
    import_torch_checkpoint(other, {"ggcnn", {2, 4}});
    ADD_FAILURE() << "a state dict of another network was imported";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("conv1.weight"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("state_dict_zip.pt"), std::string::npos) << e.what();
  }
}

}  // namespace vqgrasp::models
