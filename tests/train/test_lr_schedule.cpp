// Learning-rate schedules against PyTorch's definitions (CosineAnnealingLR with eta_min 0 and
// StepLR, both stepped once per epoch), their spelling read back, and bad spellings refused.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/lr_schedule.hpp"
#include "vqgrasp/train/options_json.hpp"

namespace vqgrasp::train {

TEST(LrSchedule, FactorsFollowPyTorchsSchedulers) {
  const LrSchedule constant;
  EXPECT_EQ(constant.factor(1, 10), 1.0);
  EXPECT_EQ(constant.factor(10, 10), 1.0);
  const LrSchedule cosine = LrSchedule::parse("cosine");
  // torch: lr_e = 0.5 * lr * (1 + cos(pi * e / T)) for e = 0, 1, ... (our epochs are 1-based).
  EXPECT_DOUBLE_EQ(cosine.factor(1, 4), 1.0);
  EXPECT_DOUBLE_EQ(cosine.factor(2, 4), 0.5 * (1 + std::sqrt(0.5)));
  EXPECT_NEAR(cosine.factor(3, 4), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(cosine.factor(4, 4), 0.5 * (1 - std::sqrt(0.5)));
  const LrSchedule step = LrSchedule::parse("step:3:0.5");
  EXPECT_EQ(step.factor(1, 10), 1.0);
  EXPECT_EQ(step.factor(3, 10), 1.0);
  EXPECT_EQ(step.factor(4, 10), 0.5);
  EXPECT_EQ(step.factor(7, 10), 0.25);
}

TEST(LrSchedule, SpellingsReadBackAndBadOnesAreRefused) {
  for (const char* spec : {"constant", "cosine", "step:3:0.5", "step:10:0.1", "step:1:1"})
    EXPECT_EQ(LrSchedule::parse(spec).to_string(), spec);
  for (const char* bad : {"", "linear", "step", "step:0:0.5", "step:3:0", "step:3:1.5",
                          "step:3:0.5x", "step:-1:0.5", "cosine:3"})
    EXPECT_THROW(LrSchedule::parse(bad), ValueError) << bad;
}

// TrainOptions survive their JSON exactly (what a resumed run is started with).
TEST(TrainOptionsJson, EveryFieldReadsBack) {
  TrainOptions o;
  o.model = "rggcnn";
  o.model_options = R"({"vqvae":{"num_codes":64}})";
  o.labelled_ratio = 0.3;
  o.labelled_first = {"02/pcd0210", "01/pcd0101"};
  o.pretrain_epochs = 7;
  o.grasp_epochs = 11;
  o.pretrain_learning_rate = 3e-4;
  o.normalise_reconstruction = false;
  o.match_decoder_scale = true;
  o.grasp_learning_rate = 0.1 + 0.2;  // not exactly 0.3: must survive bit for bit
  o.lr_schedule = LrSchedule::parse("step:5:0.3");
  o.batch_size = 5;
  o.grasp_batches_per_epoch = 17;
  o.workers = 3;
  o.sample.input = data::InputKind::kRgbd;
  o.sample.crop = {200, 224, true, false, 0.6, 0.9};
  o.sample.width_scale = 120;
  o.validation_share = 0.2;
  o.seed = 0xfedcba9876543210ULL;
  o.pretrained = "runs/p/vqvae.safetensors";
  o.pretrain_only = true;
  o.init = "runs/g/best.safetensors";
  o.precision = ConvPrecision::bf16;
  const std::string text = options_json(o);
  const TrainOptions back = options_from_json(text, "x");
  EXPECT_EQ(options_json(back), text);
  EXPECT_EQ(back.grasp_learning_rate, o.grasp_learning_rate);
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_EQ(back.sample.crop.output_size, 224);
  EXPECT_EQ(back.sample.input, data::InputKind::kRgbd);
  EXPECT_EQ(back.lr_schedule.to_string(), "step:5:0.3");
  EXPECT_EQ(back.pretrained, o.pretrained);
  EXPECT_TRUE(back.match_decoder_scale);
  EXPECT_EQ(back.init, o.init);
  EXPECT_EQ(back.precision, ConvPrecision::bf16);
  EXPECT_EQ(back.labelled_first, o.labelled_first);
  // Without images to label first the options say nothing of them, as before they existed.
  o.labelled_first.clear();
  EXPECT_FALSE(nlohmann::json::parse(options_json(o)).contains("labelled_first"));
  nlohmann::json numbers = nlohmann::json::parse(text);
  numbers["labelled_first"] = {101, 210};
  EXPECT_THROW(options_from_json(numbers.dump(), "x"), ValueError);
  // Without --init the options say nothing of it, as those written before it existed.
  o.init.clear();
  EXPECT_FALSE(nlohmann::json::parse(options_json(o)).contains("init"));
  // fp32 likewise says nothing, as the runs before the option (all fp32) did.
  o.precision = ConvPrecision::fp32;
  EXPECT_FALSE(nlohmann::json::parse(options_json(o)).contains("precision"));
  EXPECT_EQ(options_from_json(options_json(o), "x").precision, ConvPrecision::fp32);
  // A run folder written before the option existed had the plain re-initialisation.
  nlohmann::json older = nlohmann::json::parse(text);
  older.erase("match_decoder_scale");
  EXPECT_FALSE(options_from_json(older.dump(), "x").match_decoder_scale);
  try {
    options_from_json(R"({"model": "ggcnn2"})", "runs/x/last.safetensors");
    ADD_FAILURE() << "incomplete options were read";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("runs/x/last.safetensors"), std::string::npos);
  }
  // An integer field holding a float (1e300 cast to int is undefined behaviour) or a number out
  // of its type's range is refused, naming the field.
  const auto refused = [&](const std::string& field, const std::string& bad) {
    std::string edited = text;
    const std::size_t at = edited.find("\"" + field + "\":");
    ASSERT_NE(at, std::string::npos) << text;
    const std::size_t end = edited.find_first_of(",}", at);
    edited.replace(at, end - at, "\"" + field + "\":" + bad);
    try {
      options_from_json(edited, "x");
      ADD_FAILURE() << field << " " << bad << " was read";
    } catch (const ValueError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
    }
  };
  for (const char* bad : {"1e300", "2.5", "4294967296", "true"}) refused("batch_size", bad);
  refused("seed", "-1");
  refused("grasp_batches_per_epoch", "-3");
  refused("precision", "\"fp16\"");
}

}  // namespace vqgrasp::train
