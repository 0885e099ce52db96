// A run that writes its folder can be stopped after any epoch (as if killed) and resumed: it
// ends with exactly the weights, the best checkpoint and the losses of the uninterrupted run, in
// phase 1 (codebook restarts and a cosine schedule included) and phase 2. Phase 1 run alone and
// reused through TrainOptions::pretrained gives the same phase 2 as the run with both phases;
// what does not fit is refused naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "small_run.hpp"
#include "support/scratch_folder.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/options_json.hpp"
#include "vqgrasp/train/run_folder.hpp"

namespace vqgrasp::train {
namespace {
namespace fs = std::filesystem;

// RGGCNN2 with 2 + 3 epochs, a quarter held back for validation, codes restarted after one idle
// batch, a cosine schedule.
TrainOptions resumable_options() {
  TrainOptions o = small_options();
  o.pretrain_epochs = 2;
  o.grasp_epochs = 3;
  o.validation_share = 0.25;
  o.lr_schedule = LrSchedule::parse("cosine");
  o.model_options = R"({"vqvae": {"hidden_channels": 32, "num_codes": 64, "code_dim": 16,
                                  "restart_after": 1}})";
  return o;
}

std::vector<std::size_t> eight() {
  return {0, 1, 2, 3, 4, 5, 6, 7};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = testing::process_scratch_folder() / name;
  fs::remove_all(d);
  return d;
}

RunOutput into(const fs::path& dir, int stop_after_epochs = 0) {
  RunOutput output;
  output.dir = dir;
  output.stop_after_epochs = stop_after_epochs;
  return output;
}

std::vector<float> checkpoint_values(const fs::path& path) {
  std::vector<float> all;
  for (const auto& [name, t] : io::load_safetensors(path).tensors)
    for (float v : t.to_vector()) all.push_back(v);
  return all;
}

std::vector<double> losses(const TrainingRun& run) {
  std::vector<double> out;
  for (const EpochRecord& r : run.history) out.push_back(r.mean_loss);
  return out;
}

class Resume : public OneThreadTest {};

TEST_F(Resume, AStoppedRunResumesToTheWeightsOfAnUninterruptedOne) {
  const data::GraspDataset& dataset = small_dataset();
  const TrainOptions options = resumable_options();
  const fs::path whole = fresh_dir("whole");
  const TrainingRun uninterrupted = train_two_phase(dataset, eight(), options, into(whole));
  ASSERT_TRUE(uninterrupted.finished);
  ASSERT_EQ(uninterrupted.history.size(), 5u);
  std::int64_t restarted = 0;
  for (const EpochRecord& r : uninterrupted.history)
    restarted += static_cast<std::int64_t>(r.metric("restarted").value_or(0));
  EXPECT_GT(restarted, 0) << "the test should exercise code restarts";
  // Stopped in phase 1, at its end, and in phase 2.
  for (const int stop : {1, 2, 4}) {
    SCOPED_TRACE("stopped after epoch " + std::to_string(stop));
    const fs::path dir = fresh_dir("stopped" + std::to_string(stop));
    const TrainingRun stopped = train_two_phase(dataset, eight(), options, into(dir, stop));
    EXPECT_FALSE(stopped.finished);
    ASSERT_EQ(stopped.history.size(), static_cast<std::size_t>(stop));
    const RunRecord record = read_run(dir);
    EXPECT_EQ(record.info.phase, stop <= 2 ? "pretrain" : "grasp");
    EXPECT_EQ(options_json(record.options), options_json(options));
    const TrainingRun resumed = resume_two_phase(dataset, eight(), into(dir));
    EXPECT_TRUE(resumed.finished);
    EXPECT_EQ(losses(resumed), losses(uninterrupted));
    EXPECT_EQ(values_of(*resumed.model), values_of(*uninterrupted.model));
    EXPECT_EQ(checkpoint_values(dir / kBestCheckpoint), checkpoint_values(whole / kBestCheckpoint));
    EXPECT_EQ(resumed.best_val_accuracy, uninterrupted.best_val_accuracy);
  }
}

// The epoch callback can stop a run as stop_after_epochs does: it is told each epoch, the run
// stops after the one it answers false to, and resumes to the uninterrupted run's weights.
TEST_F(Resume, AnEpochCallbackThatAnswersFalseStopsTheRunResumably) {
  const data::GraspDataset& dataset = small_dataset();
  const TrainOptions options = resumable_options();
  const TrainingRun whole = train_two_phase(dataset, eight(), options, into(fresh_dir("told")));
  const fs::path dir = fresh_dir("stopped_by_callback");
  std::vector<std::string> told;
  const TrainingRun stopped =
      train_two_phase(dataset, eight(), options, into(dir), [&](const EpochRecord& r, auto&) {
        told.push_back(r.phase + std::to_string(r.epoch));
        return told.size() < 3;
      });
  EXPECT_FALSE(stopped.finished);
  EXPECT_EQ(told, (std::vector<std::string>{"pretrain1", "pretrain2", "grasp1"}));
  ASSERT_EQ(stopped.history.size(), 3u);
  EXPECT_EQ(read_run(dir).info.phase, "grasp");
  const TrainingRun resumed = resume_two_phase(dataset, eight(), into(dir), [&](auto&, auto&) {
    told.push_back("resumed");
    return true;
  });
  EXPECT_TRUE(resumed.finished);
  EXPECT_EQ(told.size(), 5u);
  EXPECT_EQ(losses(resumed), losses(whole));
  EXPECT_EQ(values_of(*resumed.model), values_of(*whole.model));
}

// The decoder's scale is matched once, on phase 2's first batch: a run resumed in phase 2 must
// not match it again (its decoder is already trained), and the option must change the weights.
TEST_F(Resume, TheDecoderScaleIsMatchedOnceAndAResumedRunKeepsIt) {
  const data::GraspDataset& dataset = small_dataset();
  TrainOptions options = resumable_options();
  options.match_decoder_scale = true;
  const TrainingRun whole = train_two_phase(dataset, eight(), options, into(fresh_dir("matched")));
  const fs::path dir = fresh_dir("matched_stopped");
  train_two_phase(dataset, eight(), options, into(dir, 3));
  const TrainingRun resumed = resume_two_phase(dataset, eight(), into(dir));
  EXPECT_TRUE(resumed.finished);
  EXPECT_EQ(values_of(*resumed.model), values_of(*whole.model));
  EXPECT_EQ(losses(resumed), losses(whole));
  const TrainingRun plain =
      train_two_phase(dataset, eight(), resumable_options(), into(fresh_dir("plain")));
  EXPECT_NE(values_of(*plain.model), values_of(*whole.model));
  EXPECT_EQ(losses(plain)[1], losses(whole)[1]) << "phase 1 does not depend on the option";
}

TEST_F(Resume, RefusesAFolderWithoutARunAndOtherTrainingImages) {
  const data::GraspDataset& dataset = small_dataset();
  const fs::path empty = fresh_dir("empty");
  fs::create_directories(empty);
  EXPECT_THROW(resume_two_phase(dataset, eight(), into(empty)), FileError);
  TrainOptions o = small_options();
  o.model = "ggcnn2";
  o.grasp_epochs = 2;
  const fs::path dir = fresh_dir("other");
  train_two_phase(dataset, eight(), o, into(dir, 1));
  try {
    resume_two_phase(dataset, {0, 1, 2, 3, 4, 5, 6, 9}, into(dir));
    ADD_FAILURE() << "resumed on other images";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("8 images"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(resume_two_phase(dataset, eight(), into(dir)).finished);
}

// A folder's images that have no labels yet (2 of 10 here) are phase 1's besides the training
// images, never phase 2's nor a baseline's; the run's stamp counts them, so a run resumed after
// another image without labels appeared is refused (phase 1 would read other images).
TEST_F(Resume, PhaseOneAlsoLearnsFromTheImagesWithoutLabels) {
  const fs::path folder = fresh_dir("partly_labelled");
  fs::copy(small_dataset().root(), folder, fs::copy_options::recursive);
  const auto copied = [&](const fs::path& file) {
    return folder / fs::relative(file, small_dataset().root());
  };
  for (const std::size_t i : {3, 8}) fs::remove(copied(small_dataset()[i].files.positive));
  const data::GraspDataset dataset(folder);
  ASSERT_EQ(dataset.size(), 8u);
  ASSERT_EQ(dataset.unlabelled().size(), 2u);
  TrainOptions o = small_options();
  o.grasp_epochs = 2;
  const fs::path dir = fresh_dir("with_unlabelled");
  const TrainingRun stopped = train_two_phase(dataset, eight(), o, into(dir, 1));
  ASSERT_EQ(stopped.history.size(), 1u);
  EXPECT_EQ(stopped.history[0].phase, "pretrain");
  EXPECT_EQ(stopped.history[0].images, 10u);  // the 8 training images and the 2 without labels
  const std::string stamp = training_images_stamp(dataset, eight(), dataset.unlabelled());
  EXPECT_EQ(
      stamp.rfind(training_images_stamp(dataset, eight()) + " and 2 without labels, fnv1a ", 0), 0u)
      << stamp;
  EXPECT_EQ(models::read_checkpoint_info(dir / "last.safetensors").extra.at("train_images"), stamp);

  fs::copy_file(copied(small_dataset()[3].files.rgb), folder / "pcd0150r.png");
  const data::GraspDataset grown(folder);
  ASSERT_EQ(grown.unlabelled().size(), 3u);
  try {
    resume_two_phase(grown, eight(), into(dir));
    ADD_FAILURE() << "resumed with other images without labels";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("and 3 without labels"), std::string::npos) << e.what();
  }
  const TrainingRun resumed = resume_two_phase(dataset, eight(), into(dir));
  EXPECT_TRUE(resumed.finished);
  EXPECT_EQ(resumed.history.back().phase, "grasp");
  EXPECT_EQ(resumed.history.back().images, 4u);  // phase 2: half of the 8 labelled images

  o.model = "ggcnn2";  // no phase 1: the images without labels are not read, nor stamped
  o.grasp_epochs = 1;
  const fs::path baseline = fresh_dir("baseline_with_unlabelled");
  train_two_phase(dataset, eight(), o, into(baseline));
  EXPECT_EQ(models::read_checkpoint_info(baseline / "last.safetensors").extra.at("train_images"),
            training_images_stamp(dataset, eight()));
}

// The data a run records for resuming comes back as written, its folder made absolute; a
// checkpoint whose metadata names no folder and split is refused naming the file.
TEST(RunData, RoundTripsThroughItsMetadataText) {
  const RunData written{"some/data", "kfold:5:2", "jacquard", "stereo"};
  const RunData read = run_data_from_json(run_data_json(written), "run/last.safetensors");
  EXPECT_EQ(read.data, fs::absolute("some/data"));
  EXPECT_EQ(read.spec, "kfold:5:2");
  EXPECT_EQ(read.dataset, "jacquard");
  EXPECT_EQ(read.jacquard_depth, "stereo");
  const RunData older = run_data_from_json(R"({"data": "/d", "spec": "image"})", "f");
  EXPECT_EQ(older.dataset, "");
  EXPECT_EQ(older.jacquard_depth, "perfect");
  for (const char* bad : {"{}", R"({"data": "/d"})", R"({"data": 3, "spec": "all"})", "not json"})
    try {
      run_data_from_json(bad, "run/last.safetensors");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("run/last.safetensors"), std::string::npos);
    }
}

// The paper pretrains once, whatever the labelled ratio: phase 1 alone, then phase 2 from its
// vqvae.safetensors, ends where the run with both phases ends.
TEST_F(Resume, APretrainedVqvaeGivesTheSamePhaseTwo) {
  const data::GraspDataset& dataset = small_dataset();
  const TrainOptions options = resumable_options();
  const TrainingRun both = train_two_phase(dataset, eight(), options, into(fresh_dir("both")));
  TrainOptions first = options;
  first.pretrain_only = true;
  const fs::path pretrain_dir = fresh_dir("pretrain");
  const TrainingRun phase1 = train_two_phase(dataset, eight(), first, into(pretrain_dir));
  ASSERT_EQ(phase1.history.size(), 2u);
  EXPECT_EQ(phase1.history.back().phase, "pretrain");
  const fs::path vqvae = pretrain_dir / kPretrainedCheckpoint;
  EXPECT_EQ(models::read_checkpoint_info(vqvae).model, "vqvae");
  TrainOptions second = options;
  second.pretrained = vqvae;
  const TrainingRun phase2 = train_two_phase(dataset, eight(), second);
  ASSERT_EQ(phase2.history.size(), 3u);
  EXPECT_EQ(phase2.history.front().phase, "grasp");
  EXPECT_EQ(values_of(*phase2.model), values_of(*both.model));
  // A cascade's checkpoint serves as well.
  second.pretrained = pretrain_dir / kLastCheckpoint;
  EXPECT_EQ(values_of(*train_two_phase(dataset, eight(), second).model), values_of(*both.model));
}

TEST_F(Resume, APretrainedCheckpointThatDoesNotFitIsRefusedNamingTheFile) {
  const data::GraspDataset& dataset = small_dataset();
  const fs::path dir = fresh_dir("misfits");
  fs::create_directories(dir);
  const auto refused = [&](const fs::path& path, const TrainOptions& o) {
    try {
      train_two_phase(dataset, eight(), o);
      ADD_FAILURE() << path << " was accepted";
    } catch (const ValueError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  };
  TrainOptions o = resumable_options();
  o.pretrained = dir / "ggcnn2.safetensors";
  models::save_checkpoint(o.pretrained, *models::make_model("ggcnn2", "{}"), {});
  refused(o.pretrained, o);
  o.pretrained = dir / "vqvae.safetensors";  // 512 codes where the model has 64
  models::save_checkpoint(o.pretrained, *models::make_model("vqvae", "{}"), {});
  refused(o.pretrained, o);
  o.model = "ggcnn2";
  EXPECT_THROW(train_two_phase(dataset, eight(), o), ValueError);  // no phase 1 to replace
}

}  // namespace
}  // namespace vqgrasp::train
