// Data-parallel training over the ranks of an mpirun launch (ctest runs this with 1 and with 2
// ranks of one thread each) ends where one process ends: the same losses, metrics and final
// weights within the stated bounds (exactly with one rank), for GGCNN2 and for RGGCNN2 with phase
// 1 (codebook restarts, with and without the EMA codebook), with batches split unevenly; every
// rank holds the same weights bit for bit; only the root writes the run folder.
//
// The bounds: the ranks add their shards' gradients in another order than one process adds the
// batch's, so gradients differ by float rounding (~1e-7 relative). Adam divides each gradient by
// its running magnitude, so where a gradient's sign rests on that rounding (a sum that cancels to
// nearly 0) the step differs by up to 2 x the learning rate in that element. Every loss must
// agree within 1e-4 relative and every weight within 2 x learning rate x steps. A phase that
// starts from the same weights as in one process must also end with at most 1 % of the weights
// off by more than 1e-5: phase 1 over one step (one batch: its code usage, restarts and EMA
// statistics are computed before any weight differs), and phase 2 over a few steps from the
// one-process phase 1's VQ-VAE. Both phases in one run are held to the first bounds only: phase 1's
// rounding moves the frozen encoder's outputs by ~1e-6, enough to flip a code choice that is a
// near-tie in phase 2, and one flipped code moves thousands of the re-initialised decoder's weights
// by more than 1e-5.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "small_run.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/train/run_folder.hpp"

namespace vqgrasp::train {
namespace {
namespace fs = std::filesystem;

// Each epoch's mean loss and metrics, relative to the value.
constexpr double kLossBound = 1e-4;
// A weight "agrees" when within this of the one-process weight; at most kDisagreeing of them may
// not, and none by more than 2 x the learning rate x the steps.
constexpr double kWeightAgreement = 1e-5;
constexpr double kDisagreeing = 0.01;

// 8 images, 2 held back for validation; 6 in phase 1 (one batch of 6: one step), 3 labelled in
// phase 2 (one batch of 3 per epoch, split 1 + 2 over two ranks).
TrainOptions parallel_options(const std::string& model) {
  TrainOptions o = small_options();
  o.model = model;
  o.batch_size = 6;
  o.pretrain_epochs = 1;
  o.grasp_epochs = 3;
  o.validation_share = 0.25;
  return o;
}

std::vector<std::size_t> eight() {
  return {0, 1, 2, 3, 4, 5, 6, 7};
}

// A temporary folder of this rank's: the root's is where the run folder must appear, the
// others' must stay empty (ranks on one machine share /tmp, so each is given its own).
fs::path rank_dir(const std::string& name) {
  const Communicator& world = Communicator::world();
  std::vector<double> pid{static_cast<double>(getpid())};
  world.broadcast(pid);
  return fs::temp_directory_path() /
         ("vqg_data_parallel_" + std::to_string(static_cast<long>(pid[0]))) /
         (name + "-rank" + std::to_string(world.rank()));
}

void expect_close(double parallel, double alone, double bound, const std::string& what) {
  EXPECT_LE(std::abs(parallel - alone), bound * std::max(1.0, std::abs(alone)))
      << what << ": " << parallel << " over the ranks, " << alone << " in one process";
}

// Which weights bound a run is held to (see the top of the file).
enum class Start { kSameWeights, kAfterPhaseOne };

// `alone_dir`, when given, is where the one-process run writes its folder (this rank's own).
void expect_same_training(const TrainOptions& options, const std::string& name,
                          Start start = Start::kSameWeights, const fs::path& alone_dir = {}) {
  const data::GraspDataset& dataset = small_dataset();
  const Communicator& world = Communicator::world();
  const fs::path dir = rank_dir(name);
  fs::remove_all(dir);
  RunOutput alone_output;
  alone_output.dir = alone_dir;
  const TrainingRun alone = train_two_phase(dataset, eight(), options, alone_output);
  RunOutput output;
  output.dir = dir;
  const TrainingRun parallel = train_two_phase(dataset, eight(), options, output, {}, world);

  ASSERT_EQ(parallel.history.size(), alone.history.size());
  for (std::size_t e = 0; e < alone.history.size(); ++e) {
    const EpochRecord &p = parallel.history[e], &a = alone.history[e];
    const std::string epoch = a.phase + " epoch " + std::to_string(a.epoch);
    EXPECT_EQ(p.images, a.images) << epoch;
    expect_close(p.mean_loss, a.mean_loss, kLossBound, epoch + " loss");
    ASSERT_EQ(p.metrics.size(), a.metrics.size()) << epoch;
    for (std::size_t m = 0; m < a.metrics.size(); ++m)
      expect_close(p.metrics[m].second, a.metrics[m].second, kLossBound,
                   epoch + " " + a.metrics[m].first);
    if (world.size() == 1) {
      EXPECT_EQ(p.mean_loss, a.mean_loss) << epoch;
    }
  }
  const std::vector<float> weights = values_of(*parallel.model),
                           reference = values_of(*alone.model);
  ASSERT_EQ(weights.size(), reference.size());
  double difference = 0.0;
  std::size_t disagreeing = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double d = std::abs(static_cast<double>(weights[i]) - reference[i]);
    difference = std::max(difference, d);
    disagreeing += d > kWeightAgreement;
  }
  std::size_t steps = 0;
  for (const EpochRecord& r : alone.history) steps += (r.images + 5) / 6;  // batches of 6 or fewer
  const double largest_step =
      std::max(options.pretrain_learning_rate, options.grasp_learning_rate) * 2.0 * steps;
  EXPECT_LE(difference, largest_step);
  if (start == Start::kSameWeights) {
    EXPECT_LE(static_cast<double>(disagreeing), kDisagreeing * static_cast<double>(weights.size()));
  }
  if (world.size() == 1) {
    EXPECT_EQ(weights, reference);
  }
  std::cerr << options.model << " over " << world.size() << " ranks: " << disagreeing << " of "
            << weights.size() << " weights differ by more than " << kWeightAgreement
            << ", the largest by " << difference << "\n";

  const std::vector<float> every_rank = world.gather_all(weights);
  for (int r = 1; r < world.size(); ++r)
    EXPECT_TRUE(std::equal(weights.begin(), weights.end(), every_rank.begin() + r * weights.size()))
        << "rank " << r << " holds other weights than rank 0";
  EXPECT_EQ(fs::exists(dir / kLastCheckpoint), world.is_root());
  EXPECT_EQ(fs::exists(dir / kHistoryFile), world.is_root());
}

class DataParallel : public OneThreadTest {};

TEST_F(DataParallel, Ggcnn2EndsWhereOneProcessEnds) {
  expect_same_training(parallel_options("ggcnn2"), "ggcnn2");
}

// A cascade's phase 1 alone, then its phase 2 from the one-process phase 1's VQ-VAE (each phase
// from the same weights over the ranks as in one process), then both phases in one run.
void expect_same_cascade_training(const TrainOptions& options, const std::string& name) {
  TrainOptions first = options;
  first.pretrain_only = true;
  const fs::path pretrained = rank_dir(name + "-pretrained");
  fs::remove_all(pretrained);
  expect_same_training(first, name + "-phase1", Start::kSameWeights, pretrained);
  TrainOptions second = options;
  second.pretrained = pretrained / kPretrainedCheckpoint;
  expect_same_training(second, name + "-phase2");
  expect_same_training(options, name + "-both", Start::kAfterPhaseOne);
}

TEST_F(DataParallel, Rggcnn2WithCodeRestartsEndsWhereOneProcessEnds) {
  TrainOptions o = parallel_options("rggcnn2");
  o.model_options = R"({"vqvae": {"hidden_channels": 32, "num_codes": 64, "code_dim": 16,
                                  "restart_after": 1}})";
  expect_same_cascade_training(o, "restarts");
}

TEST_F(DataParallel, Rggcnn2WithAnEmaCodebookEndsWhereOneProcessEnds) {
  TrainOptions o = parallel_options("rggcnn2");
  o.model_options = R"({"vqvae": {"hidden_channels": 32, "num_codes": 64, "code_dim": 16,
                                  "ema": true, "restart_after": 1}})";
  expect_same_cascade_training(o, "ema");
}

}  // namespace
}  // namespace vqgrasp::train
