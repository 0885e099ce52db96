// Importing a released PyTorch network and exporting a checkpoint as ONNX (what
// import_checkpoint and export_onnx call): the imported checkpoint carries its authors'
// preprocessing, so the detector prepares images as they did; the ONNX export is made for the
// checkpoint's input size; a file that cannot be read is refused naming it, with nothing written.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/scratch_folder.hpp"
#include "vqgrasp/detect/checkpoint_conversion.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {
namespace {
namespace fs = std::filesystem;

TEST(CheckpointConversion, AnImportedNetworkCarriesItsPreprocessingAndExportsAtItsSize) {
  const fs::path released = fs::path(VQG_SHARED_DATA_DIR) / "pretrained" / "dougsm_ggcnn" /
                            "ggcnn2_epoch_50_cornell_statedict.pt";
  if (!fs::exists(released)) GTEST_SKIP() << "no released network " << released;
  const fs::path dir = testing::process_scratch_folder() / "conversion";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto model = import_checkpoint(released, dir / "ggcnn2.safetensors", {"ggcnn2", {2, 4}});
  EXPECT_EQ(model->name(), "ggcnn2");
  const models::CheckpointInfo info = models::read_checkpoint_info(dir / "ggcnn2.safetensors");
  EXPECT_EQ(info.phase, "imported");
  EXPECT_EQ(info.extra.at("source"), released.filename().string());
  EXPECT_EQ(info.extra.at("input"), "depth");
  const GraspDetector detector(dir / "ggcnn2.safetensors");
  EXPECT_EQ(detector.input(), data::InputKind::kDepth);
  EXPECT_EQ(detector.options().crop_size, 300);

  const OnnxExport exported = export_onnx_file(dir / "ggcnn2.safetensors", dir / "ggcnn2.onnx");
  EXPECT_EQ(exported.model, "ggcnn2");
  EXPECT_EQ(exported.input_shape, (std::vector<std::int64_t>{1, 1, 300, 300}));
  EXPECT_GT(fs::file_size(dir / "ggcnn2.onnx"), fs::file_size(dir / "ggcnn2.safetensors") / 2);
  EXPECT_EQ(export_onnx_file(dir / "ggcnn2.safetensors", dir / "small.onnx", 64).input_shape,
            (std::vector<std::int64_t>{1, 1, 64, 64}));

  EXPECT_THROW(export_onnx_file(dir / "missing.safetensors", dir / "missing.onnx"), FileError);
  EXPECT_THROW(import_checkpoint(dir / "missing.pt", dir / "missing.safetensors", {}), FileError);
  EXPECT_FALSE(fs::exists(dir / "missing.onnx"));
  EXPECT_FALSE(fs::exists(dir / "missing.safetensors"));
}

}  // namespace
}  // namespace vqgrasp::detect
