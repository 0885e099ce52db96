// Two-phase training on a small synthetic Cornell-format set: phase 1 trains the whole VQ-VAE,
// phase 2 leaves the encoder and codebook exactly as phase 1 left them, starts from a fresh
// decoder, uses only the labelled share, and lowers the grasp loss; phase 1 keeps its codebook in
// use (the collapse to a few codes that left RGGCNN2 detecting nothing on real images).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "small_run.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/width_calibration.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/cascade.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/report.hpp"
#include "vqgrasp/train/run_folder.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

TEST(TwoPhase, FreezesTheRepresentationAndTrainsOnTheLabelledShare) {
  const data::GraspDataset& dataset = small_dataset();
  ASSERT_EQ(dataset.size(), 10u);
  std::vector<std::size_t> train(8);
  for (std::size_t i = 0; i < train.size(); ++i) train[i] = i;
  std::vector<float> encoder_after_phase1, decoder_after_phase1;
  const TrainingRun run = train_two_phase(
      dataset, train, small_options(), {}, [&](const EpochRecord& record, models::Model& m) {
        auto& cascade = dynamic_cast<models::Cascade&>(m);
        if (record.phase == "pretrain") {
          encoder_after_phase1 = values_of(cascade.vqvae().submodule("encoder"));
          decoder_after_phase1 = values_of(cascade.vqvae().submodule("decoder"));
        }
        return true;
      });
  ASSERT_EQ(run.history.size(), 7u);
  EXPECT_EQ(run.history.front().phase, "pretrain");
  EXPECT_EQ(run.history.front().images, 8u);  // phase 1 sees every training image
  EXPECT_EQ(run.history.back().phase, "grasp");
  EXPECT_EQ(run.history.back().images, 4u);  // phase 2 only the labelled half
  EXPECT_EQ(run.partition.labelled.size(), 4u);
  auto& cascade = dynamic_cast<models::Cascade&>(*run.model);
  EXPECT_EQ(values_of(cascade.vqvae().submodule("encoder")), encoder_after_phase1);
  EXPECT_NE(values_of(cascade.vqvae().submodule("decoder")), decoder_after_phase1);
  EXPECT_LT(run.history.back().mean_loss, run.history[1].mean_loss);
}

TEST(TwoPhase, BaselinesSkipPretrainingAndUnknownModelsAreRefused) {
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.grasp_epochs = 1;
  const TrainingRun run = train_two_phase(small_dataset(), {0, 1, 2, 3}, o);
  ASSERT_EQ(run.history.size(), 1u);
  EXPECT_EQ(run.history[0].phase, "grasp");
  o.model = "vqvae";
  EXPECT_THROW(train_two_phase(small_dataset(), {0, 1}, o), Error);
}

// --init: phase 2 starts from a checkpoint's weights (so with a learning rate of 0 it ends on
// them exactly, and with training it moves from them); a cascade, and weights of another shape,
// are refused naming the file.
TEST(TwoPhase, InitStartsPhaseTwoFromACheckpointsWeights) {
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.grasp_epochs = 1;
  const std::shared_ptr<models::Model> start = models::make_model("ggcnn2", "{}", 99);
  const auto file = testing::process_scratch_folder() / "init_ggcnn2.safetensors";
  models::save_checkpoint(file, *start, {});
  o.init = file;
  o.grasp_learning_rate = 0;
  EXPECT_EQ(values_of(*train_two_phase(small_dataset(), {0, 1, 2, 3}, o).model), values_of(*start));
  o.grasp_learning_rate = 3e-3;
  const std::vector<float> trained =
      values_of(*train_two_phase(small_dataset(), {0, 1, 2, 3}, o).model);
  EXPECT_NE(trained, values_of(*start));
  o.init.clear();
  EXPECT_NE(values_of(*train_two_phase(small_dataset(), {0, 1, 2, 3}, o).model), trained);

  o.init = file;
  o.model = "rggcnn2";
  EXPECT_THROW(train_two_phase(small_dataset(), {0, 1, 2, 3}, o), ValueError);
  o.model = "ggcnn2";
  const auto other = testing::process_scratch_folder() / "init_narrow_ggcnn2.safetensors";
  models::save_checkpoint(other, *models::make_model("ggcnn2", R"({"filters": [8, 8, 16, 8]})", 1),
                          {});
  o.init = other;
  try {
    train_two_phase(small_dataset(), {0, 1, 2, 3}, o);
    ADD_FAILURE() << "started from weights of another shape";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(other.string()), std::string::npos) << e.what();
  }
}

// --input depth and rgbd set every network's input channels (a cascade's VQ-VAE and grasp
// network alike), so both train without extra options; a contradicting count is refused.
TEST(TwoPhase, TheInputKindSetsTheInputChannels) {
  for (const auto& [input, channels] :
       {std::pair{data::InputKind::kDepth, 1}, std::pair{data::InputKind::kRgbd, 4}})
    for (const char* model : {"ggcnn2", "rggcnn2"}) {
      SCOPED_TRACE(std::string(model) + " " + data::to_string(input));
      TrainOptions o = small_options();
      o.model = model;
      o.sample.input = input;
      o.grasp_epochs = 1;
      const TrainingRun run = train_two_phase(small_dataset(), {0, 1, 2, 3}, o);
      EXPECT_EQ(run.model->input_channels(), channels);
      EXPECT_TRUE(std::isfinite(run.history.back().mean_loss));
    }
  TrainOptions o = small_options();
  o.sample.input = data::InputKind::kDepth;
  o.model_options = R"({"vqvae": {"input_channels": 3}})";
  EXPECT_THROW(train_two_phase(small_dataset(), {0, 1, 2, 3}, o), ValueError);
}

// A learning rate of 1e30 blows the weights up after the first step: the run stops at the first
// non-finite loss with a message naming phase, epoch and batch.
TEST(TwoPhase, ANonFiniteLossStopsTheRunNamingWhere) {
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.grasp_learning_rate = 1e30;
  o.grasp_epochs = 3;
  try {
    train_two_phase(small_dataset(), {0, 1, 2, 3, 4, 5, 6, 7}, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grasp epoch "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(" batch "), std::string::npos) << e.what();
  }
}

// Images to label first are the labelled share (by id, in the order given), and a validation
// image cannot be one of them.
TEST(TwoPhase, ImagesToLabelFirstAreTheLabelledShare) {
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.validation_share = 0.25;   // 2 of the 8 held back, 6 to train on
  o.labelled_ratio = 1.0 / 3;  // 2 of the 6
  o.grasp_epochs = 1;
  o.grasp_batches_per_epoch = 1;
  const std::vector<std::size_t> train{0, 1, 2, 3, 4, 5, 6, 7};
  const data::GraspDataset& dataset = small_dataset();
  const TrainingRun plain = train_two_phase(dataset, train, o);
  const std::vector<std::size_t>& rest = plain.partition.unlabelled;  // 4 images, sorted
  ASSERT_EQ(rest.size(), 4u);
  o.labelled_first = {data::image_id(dataset[rest[3]]), data::image_id(dataset[rest[0]])};
  const TrainingRun chosen = train_two_phase(dataset, train, o);
  EXPECT_EQ(chosen.validation, plain.validation);
  EXPECT_EQ(chosen.partition.labelled, (std::vector<std::size_t>{rest[0], rest[3]}));
  o.labelled_first = {data::image_id(dataset[plain.validation[0]])};
  try {
    train_two_phase(dataset, train, o);
    ADD_FAILURE() << "a validation image was labelled";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + o.labelled_first[0] +
                                         "', to be labelled first, is not one of the run's "
                                         "training images (6 after validation is held back)"),
              std::string::npos)
        << e.what();
  }
}

// A validation share of 0.25 of 8 images holds back 2, trained on in neither phase, and every
// phase-2 epoch records their accuracy with its Wilson interval; the model ends in training mode.
TEST(TwoPhase, ValidationImagesAreHeldBackAndScoredAfterEveryGraspEpoch) {
  TrainOptions o = small_options();
  o.validation_share = 0.25;
  o.grasp_epochs = 2;
  std::vector<std::size_t> train(8);
  for (std::size_t i = 0; i < train.size(); ++i) train[i] = i;
  const TrainingRun run = train_two_phase(small_dataset(), train, o);
  ASSERT_EQ(run.validation.size(), 2u);
  for (std::size_t v : run.validation) {
    EXPECT_EQ(std::count(run.partition.labelled.begin(), run.partition.labelled.end(), v), 0);
    EXPECT_EQ(std::count(run.partition.unlabelled.begin(), run.partition.unlabelled.end(), v), 0);
  }
  EXPECT_EQ(run.history.front().images, 6u);  // phase 1: the 6 others
  ASSERT_EQ(run.history.size(), 3u);
  for (const EpochRecord& r : run.history) {
    std::map<std::string, double> m(r.metrics.begin(), r.metrics.end());
    if (r.phase == "pretrain") {
      EXPECT_EQ(m.count("val_accuracy"), 0u);
      continue;
    }
    ASSERT_EQ(m.count("val_accuracy"), 1u);
    const double accuracy = m["val_accuracy"];
    EXPECT_TRUE(accuracy == 0.0 || accuracy == 0.5 || accuracy == 1.0) << accuracy;
    EXPECT_LE(m["val_ci_low"], accuracy);
    EXPECT_GE(m["val_ci_high"], accuracy);
    EXPECT_GT(m["val_ci_high"], m["val_ci_low"]);
  }
  EXPECT_TRUE(run.model->is_training());
  o.validation_share = 1.0;
  EXPECT_THROW(train_two_phase(small_dataset(), train, o), ValueError);
}

// After phase 2, best.safetensors and last.safetensors get the width calibration measured on the
// validation images alone (never trained on), and the detector applies it; with fewer than
// kMinCalibrationImages validation images that detect a grasp, neither stores one, so both are
// scored with the raw widths. Phase 2 starts from the PyTorch GGCNN2 fixture at learning rate 0,
// which detects grasps on the real Cornell images (test_predict_grasp), so there is an opening
// to measure.
TEST(TwoPhase, BothCheckpointsStoreTheWidthCalibrationOfTheValidationImagesAlone) {
  const std::filesystem::path cornell =
      std::filesystem::path(VQG_SHARED_DATA_DIR) / "cornell_real" / "01";
  if (!std::filesystem::exists(cornell)) GTEST_SKIP() << "no real Cornell samples at " << cornell;
  const data::GraspDataset dataset(cornell);
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.init = std::filesystem::path(VQG_FIXTURE_DIR) / "models" / "ggcnn2_checkpoint.safetensors";
  o.sample.crop = {};  // 300 x 300, as test_predict_grasp detects
  o.labelled_ratio = 0.1;
  o.validation_share = 0.3;
  o.grasp_epochs = 1;
  o.grasp_batches_per_epoch = 1;
  o.grasp_learning_rate = 0;
  std::vector<std::size_t> train(80);
  for (std::size_t i = 0; i < train.size(); ++i) train[i] = i;
  RunOutput output;
  output.dir = testing::process_scratch_folder() / "width-calibration";
  const TrainingRun run = train_two_phase(dataset, train, o, output);
  ASSERT_EQ(run.validation.size(), 24u);
  const std::optional<double> measured = detect::measure_width_calibration(
      output.dir / "best.safetensors", dataset, run.validation, detect::kMinCalibrationImages);
  ASSERT_TRUE(measured.has_value()) << "fewer than 20 validation images with a detection";
  EXPECT_GT(*measured, 0);
  // Not the factor of the images it trained on (the labelled ones).
  const std::optional<double> on_labelled = detect::measure_width_calibration(
      output.dir / "best.safetensors", dataset, run.partition.labelled);
  ASSERT_TRUE(on_labelled.has_value());
  EXPECT_NE(*on_labelled, *measured);
  for (const char* name : {"best.safetensors", "last.safetensors"}) {
    const std::filesystem::path checkpoint = output.dir / name;
    const models::CheckpointInfo info = models::read_checkpoint_info(checkpoint);
    EXPECT_EQ(std::stod(info.extra.at("width_calibration")), *measured) << name;
    EXPECT_EQ(detect::GraspDetector(checkpoint).options().width_calibration, *measured) << name;
  }

  // 12 training images: 4 held back for validation, too few to measure from.
  o.labelled_ratio = 1;
  train.resize(12);
  output.dir = testing::process_scratch_folder() / "width-calibration-few";
  const TrainingRun few = train_two_phase(dataset, train, o, output);
  ASSERT_EQ(few.validation.size(), 4u);
  for (const char* name : {"best.safetensors", "last.safetensors"}) {
    const std::filesystem::path checkpoint = output.dir / name;
    EXPECT_EQ(models::read_checkpoint_info(checkpoint).extra.count("width_calibration"), 0u)
        << name;
    EXPECT_EQ(detect::GraspDetector(checkpoint).options().width_calibration, 1.0) << name;
  }
}

TEST(TwoPhase, EpochsSinceBestCountsTheGraspEpochsThatDidNotRaiseIt) {
  const auto epoch = [](const std::string& phase, std::optional<double> accuracy) {
    EpochRecord r;
    r.phase = phase;
    if (accuracy) r.metrics.emplace_back("val_accuracy", *accuracy);
    return r;
  };
  std::vector<EpochRecord> history{epoch("pretrain", std::nullopt)};
  EXPECT_EQ(epochs_since_best(history), 0);
  for (int i = 0; i < 5; ++i) history.push_back(epoch("grasp", 0.0));
  EXPECT_EQ(epochs_since_best(history), 0);  // nothing learnt yet: a slow start is not counted
  for (const double a : {0.5, 0.5, 0.25}) history.push_back(epoch("grasp", a));
  EXPECT_EQ(epochs_since_best(history), 2);  // a tie does not raise the best
  history.push_back(epoch("grasp", 0.75));
  EXPECT_EQ(epochs_since_best(history), 0);
  history.push_back(epoch("grasp", std::nullopt));  // an epoch without validation is not counted
  EXPECT_EQ(epochs_since_best(history), 0);
}

// Early stopping, through a resumed run whose history says what validation scored: phase 2's
// first three epochs (val 0 on these tiny images) are rewritten in last.safetensors to score
// 0.5, 0.5 and 0.25. With a patience of 2 the resumed run stops at once; with 3 it runs one more
// epoch (which scores 0) and stops; without patience it runs to the end. All count as finished.
TEST(TwoPhase, PatienceStopsPhaseTwoWhenValidationStopsImproving) {
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.validation_share = 0.25;
  o.grasp_epochs = 6;
  std::vector<std::size_t> train(8);
  for (std::size_t i = 0; i < train.size(); ++i) train[i] = i;
  const auto resumed_epochs = [&](int patience) {
    o.patience = patience;
    RunOutput output;
    output.dir = testing::process_scratch_folder() / ("patience" + std::to_string(patience));
    output.stop_after_epochs = 3;
    EXPECT_FALSE(train_two_phase(small_dataset(), train, o, output).finished);
    const std::filesystem::path last = output.dir / "last.safetensors";
    io::SafetensorsContents file = io::load_safetensors(last);
    std::vector<EpochRecord> history = history_from_json(file.metadata.at("history"), "test");
    EXPECT_EQ(history.size(), 3u);
    const double scores[] = {0.5, 0.5, 0.25};
    for (std::size_t i = 0; i < history.size(); ++i)
      for (auto& [name, value] : history[i].metrics)
        if (name == "val_accuracy") value = scores[i];
    file.metadata["history"] = history_json(history);
    io::save_safetensors(last, file.tensors, file.metadata);
    output.stop_after_epochs = 0;
    const TrainingRun run = resume_two_phase(small_dataset(), train, output);
    EXPECT_TRUE(run.finished);
    return run.history.size();
  };
  EXPECT_EQ(resumed_epochs(2), 3u);
  EXPECT_EQ(resumed_epochs(3), 4u);
  EXPECT_EQ(resumed_epochs(0), 6u);
}

// Phase 1 on 8 synthetic images, 4 epochs of 2 batches, a VQ-VAE with K = 64 codes: with the
// defaults (idle codes restarted, reconstruction weighed by the inverse variance) the last epoch
// uses many codes; with neither, as before, the codebook collapses to a handful.
double last_perplexity(bool remedies) {
  TrainOptions o = small_options();
  o.pretrain_epochs = 4;
  o.grasp_epochs = 1;
  o.normalise_reconstruction = remedies;
  o.model_options = std::string(R"({"vqvae": {"hidden_channels": 32, "num_codes": 64, )") +
                    R"("code_dim": 16, "restart_after": )" + (remedies ? "2" : "0") + "}}";
  std::vector<std::size_t> train(8);
  for (std::size_t i = 0; i < train.size(); ++i) train[i] = i;
  const TrainingRun run = train_two_phase(small_dataset(), train, o);
  const EpochRecord& last = run.history[3];
  EXPECT_EQ(last.phase, "pretrain");
  EXPECT_TRUE(last.metric("perplexity").has_value()) << "no perplexity in the phase-1 record";
  return last.metric("perplexity").value_or(0.0);
}

TEST(TwoPhase, PhaseOneKeepsTheCodebookInUse) {
  const double with = last_perplexity(true), without = last_perplexity(false);
  EXPECT_GT(with, 5.0) << "without the remedies: " << without;  // collapsed: about 1
  EXPECT_LT(without, with / 2) << "with the remedies: " << with;
}

}  // namespace vqgrasp::train

namespace vqgrasp::train {
namespace {
using Bf16Training = OneThreadTest;

std::vector<double> epoch_losses(const TrainingRun& run) {
  std::vector<double> losses;
  for (const EpochRecord& r : run.history) losses.push_back(r.mean_loss);
  return losses;
}
}  // namespace

// A bf16 run's loss falls as the fp32 run's does (GGCNN2, 24 steps: the first epoch's mean within
// 2 % of fp32's, the last within 10 %, each below a fifth of its first), its weights end elsewhere
// (bf16 ran), its checkpoint records the precision and the training leaves the process's
// precision as it found it; resumed after an epoch, it keeps bf16 and ends on the weights of an
// uninterrupted bf16 run.
TEST_F(Bf16Training, FallsLikeFp32AndIsRecordedAndKeptOnResume) {
  if (!bf16_available()) GTEST_SKIP() << "this CPU has no AVX-512 BF16 instructions";
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.labelled_ratio = 1;
  o.grasp_batches_per_epoch = 4;  // 24 steps
  // A gentle rate, so that the descent is smooth: at small_options' 3e-3 it spikes in the third
  // epoch and the runs of two compilers part (last epoch 0.10 by GCC, 0.49 by clang, fp32 and
  // bf16 alike), which would test the compiler rather than the precision.
  o.grasp_learning_rate = 1e-3;
  const TrainingRun fp32 = train_two_phase(small_dataset(), {0, 1, 2, 3, 4, 5, 6, 7}, o);
  o.precision = ConvPrecision::bf16;
  const TrainingRun bf16 = train_two_phase(small_dataset(), {0, 1, 2, 3, 4, 5, 6, 7}, o);
  EXPECT_EQ(conv_precision(), ConvPrecision::fp32);
  const std::vector<double> want = epoch_losses(fp32), got = epoch_losses(bf16);
  ASSERT_EQ(got.size(), want.size());
  // Measured: the first epochs within 0.1 %, the last within 0.2 % (GCC) and 0.8 % (clang with
  // the sanitizers), both 7 times below their start.
  EXPECT_NEAR(got.front(), want.front(), 0.02 * want.front());
  EXPECT_NEAR(got.back(), want.back(), 0.10 * want.back());
  EXPECT_LT(got.back(), 0.2 * got.front());
  EXPECT_LT(want.back(), 0.2 * want.front());
  EXPECT_NE(values_of(*bf16.model), values_of(*fp32.model));

  const auto dir = testing::process_scratch_folder() / "bf16_run";
  RunOutput output;
  output.dir = dir;
  output.stop_after_epochs = 2;
  EXPECT_FALSE(train_two_phase(small_dataset(), {0, 1, 2, 3, 4, 5, 6, 7}, o, output).finished);
  EXPECT_EQ(read_run(dir).options.precision, ConvPrecision::bf16);
  output.stop_after_epochs = 0;
  const TrainingRun resumed = resume_two_phase(small_dataset(), {0, 1, 2, 3, 4, 5, 6, 7}, output);
  EXPECT_EQ(values_of(*resumed.model), values_of(*bf16.model));
}
}  // namespace vqgrasp::train
