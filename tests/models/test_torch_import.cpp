// dougsm/ggcnn's released GG-CNN and GG-CNN2 imported from their PyTorch files without PyTorch:
// the options read off the shapes (GG-CNN2 as released upsamples bilinearly), every weight equal
// to the file's, a forward pass of the right shape; a file of another network is refused naming
// the file and what is missing.
#include <gtest/gtest.h>

#include <filesystem>

#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/io/torch_checkpoint.hpp"
#include "vqgrasp/models/ggcnn2.hpp"
#include "vqgrasp/models/torch_import.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
namespace fs = std::filesystem;
const fs::path kDougsm = fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "dougsm_ggcnn";

void expect_weights_of(const GraspModel& model, const fs::path& file) {
  const io::TorchCheckpoint c = io::read_torch_checkpoint(file);
  const auto parameters = model.named_parameters();
  ASSERT_EQ(parameters.size(), c.tensors.size());
  for (std::size_t i = 0; i < c.tensors.size(); ++i) {
    EXPECT_EQ(parameters[i].first, c.tensors[i].first);
    EXPECT_EQ(parameters[i].second.to_vector(), c.tensors[i].second.to_vector())
        << c.tensors[i].first;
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
