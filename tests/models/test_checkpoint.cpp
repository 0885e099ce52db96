// Checkpoints: round trip with metadata and optimiser state, bare weights (format version 0),
// refusal of newer versions, exact mismatch reports, truncated and corrupted files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "nn/pytorch_fixture.hpp"
#include "support/scratch_folder.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/optim/factory.hpp"
#include "vqgrasp/optim/sgd.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {
namespace fs = std::filesystem;

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = vqgrasp::testing::process_scratch_folder() /
           ("checkpoint_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name) const { return dir_ / name; }

  // Expects `f` to throw an Error whose message contains `text`.
  template <typename E, typename F>
  static void expect_error(F f, const std::string& text) {
    try {
      f();
      ADD_FAILURE() << "no error; expected one containing '" << text << "'";
    } catch (const E& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
};

TEST_F(Checkpoint, RoundTripWithMetadataAndOptimiserState) {
  auto model = make_model("ggcnn2", R"({"input_channels": 1})", 1);
  optim::Adam adam(model->named_parameters(), optim::AdamOptions{2e-3});
  Generator gen(2);
  const Tensor x = Tensor::uniform({1, 1, 16, 16}, 0, 1, gen);
  sum(model->forward_outputs(x)[0].second).backward();
  adam.step();

  CheckpointInfo info;
  info.phase = "grasp";
  info.epoch = 12;
  info.labelled_ratio = 0.25;
  info.split = R"({"kind":"image-wise","folds":5,"fold":0})";
  info.held_out = {"pcd0100", "pcd0132"};
  info.extra["note"] = "kept";
  save_checkpoint(file("a.safetensors"), *model, info, &adam);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);

  auto other = make_model("ggcnn2", R"({"input_channels": 1})", 9);
  // Resuming: the optimiser is rebuilt from the checkpoint's name and options, then loaded.
  const CheckpointInfo header = read_checkpoint_info(file("a.safetensors"));
  const auto other_adam =
      optim::make_optimizer(header.optimizer, other->named_parameters(), header.optimizer_options);
  EXPECT_EQ(other_adam->options_json(), adam.options_json());
  const CheckpointInfo back = load_checkpoint(file("a.safetensors"), *other, other_adam.get());
  EXPECT_EQ(back.format_version, kCheckpointFormatVersion);
  EXPECT_EQ(back.model, "ggcnn2");
  EXPECT_EQ(back.options, model->options_json());
  EXPECT_EQ(back.phase, "grasp");
  EXPECT_EQ(back.epoch, 12);
  EXPECT_EQ(back.labelled_ratio, 0.25);
  EXPECT_EQ(back.split, info.split);
  EXPECT_EQ(back.held_out, info.held_out);
  EXPECT_EQ(back.optimizer, "adam");
  EXPECT_EQ(back.extra.at("note"), "kept");
  EXPECT_FALSE(back.library_version.empty());
  for (std::size_t i = 0; i < model->state().size(); ++i)
    EXPECT_EQ(other->state()[i].second.to_vector(), model->state()[i].second.to_vector());
  for (std::size_t i = 0; i < adam.state().size(); ++i)
    EXPECT_EQ(other_adam->state()[i].second.to_vector(), adam.state()[i].second.to_vector());

  auto rebuilt = load_model(file("a.safetensors"));
  EXPECT_EQ(rebuilt->forward_outputs(x)[3].second.to_vector(),
            model->forward_outputs(x)[3].second.to_vector());
}

TEST_F(Checkpoint, BareWeightsAreFormatVersionZero) {
  auto model = make_model("ggcnn", "{}", 1);
  io::save_safetensors(file("bare.safetensors"), model->state());
  auto other = make_model("ggcnn", "{}", 2);
  EXPECT_EQ(load_checkpoint(file("bare.safetensors"), *other).format_version, 0);
  EXPECT_EQ(other->parameters()[0].to_vector(), model->parameters()[0].to_vector());
  expect_error<FileError>([&] { load_model(file("bare.safetensors")); }, "names no model");
}

TEST_F(Checkpoint, NewerFormatVersionIsRefusedByNumber) {
  auto model = make_model("ggcnn", "{}", 1);
  io::save_safetensors(file("v7.safetensors"), model->state(), {{"format_version", "7"}});
  expect_error<FileError>([&] { load_checkpoint(file("v7.safetensors"), *model); },
                          "checkpoint format version 7 is not supported");
  io::save_safetensors(file("vx.safetensors"), model->state(), {{"format_version", "one"}});
  expect_error<FileError>([&] { read_checkpoint_info(file("vx.safetensors")); },
                          "'format_version' is not an integer");
}

TEST_F(Checkpoint, MismatchesAreListedExactly) {
  auto model = make_model("ggcnn2", R"({"input_channels": 1})");
  const fs::path python = testing::model_fixture_path("ggcnn2_checkpoint");
  expect_error<ValueError>([&] { load_checkpoint(python, *model); },
                           "'features.0.weight' has shape [16, 3, 11, 11], the GGCNN2 expects "
                           "[16, 1, 11, 11]");
  auto ggcnn = make_model("ggcnn");
  expect_error<ValueError>([&] { load_checkpoint(python, *ggcnn); },
                           "holds a 'ggcnn2' model, not a 'ggcnn'");
  nn::NamedTensors tensors = make_model("ggcnn")->state();
  tensors.erase(tensors.begin() + 1);  // conv1.bias
  tensors.emplace_back("conv9.weight", Tensor::zeros({2, 2}));
  io::save_safetensors(file("odd.safetensors"), tensors);
  try {
    load_checkpoint(file("odd.safetensors"), *ggcnn);
    FAIL();
  } catch (const ValueError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("odd.safetensors"), std::string::npos) << m;
    EXPECT_NE(m.find("2 mismatches"), std::string::npos) << m;
    EXPECT_NE(m.find("missing 'conv1.bias' [32]"), std::string::npos) << m;
    EXPECT_NE(m.find("unexpected 'conv9.weight' [2, 2]"), std::string::npos) << m;
  }
}

TEST_F(Checkpoint, OptimiserStateMustMatch) {
  auto model = make_model("ggcnn");
  optim::Adam adam(model->named_parameters());
  save_checkpoint(file("adam.safetensors"), *model, {}, &adam);
  optim::SGD sgd(model->named_parameters());
  expect_error<ValueError>([&] { load_checkpoint(file("adam.safetensors"), *model, &sgd); },
                           "holds 'adam' optimiser state, not 'sgd'");
  save_checkpoint(file("none.safetensors"), *model, {});
  expect_error<ValueError>([&] { load_checkpoint(file("none.safetensors"), *model, &adam); },
                           "holds no optimiser state");
}

TEST_F(Checkpoint, TruncatedCorruptedAndWrongDtypeFilesGiveClearErrors) {
  auto model = make_model("ggcnn");
  save_checkpoint(file("good.safetensors"), *model, {});
  const auto size = fs::file_size(file("good.safetensors"));
  fs::copy_file(file("good.safetensors"), file("short.safetensors"));
  fs::resize_file(file("short.safetensors"), size / 2);
  expect_error<FileError>([&] { load_checkpoint(file("short.safetensors"), *model); },
                          "short.safetensors");
  fs::copy_file(file("good.safetensors"), file("bad.safetensors"));
  {
    std::fstream f(file("bad.safetensors"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(12);
    f.write("\x01\x02\x03\x04garbage", 11);
  }
  expect_error<FileError>([&] { load_checkpoint(file("bad.safetensors"), *model); },
                          "bad.safetensors");
  expect_error<FileError>(
      [&] { load_checkpoint(testing::model_fixture_path("bad_dtype"), *model); }, "I64");
  expect_error<FileError>([&] { load_checkpoint(file("absent.safetensors"), *model); },
                          "absent.safetensors");
}

}  // namespace
}  // namespace vqgrasp::models
