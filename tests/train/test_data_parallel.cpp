// Data-parallel training over the ranks of an mpirun launch (ctest runs this with 1 and with 2
// ranks of one thread each) ends where one process ends: the same losses, metrics and final
// weights within float rounding of the summed gradients (exactly with one rank), for GGCNN2 and
// for RGGCNN2 with phase 1 (codebook restarts, with and without the EMA codebook), with batches
// split unevenly; every rank holds the same weights bit for bit; only the root writes the folder.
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

// Largest difference allowed between a weight trained over two ranks and over one, relative to
// the largest weight: the ranks sum their shards' gradients in another order than one process
// sums the batch's, and a few Adam steps carry that rounding (measured: below 1e-6).
constexpr double kWeightBound = 1e-4;
// The same for each epoch's mean loss and metrics, relative to the value.
constexpr double kLossBound = 1e-4;

// 8 images, 2 held back for validation; 6 in phase 1 (batches of 4 and 2), 3 labelled in phase 2
// (one batch of 3, split 1 + 2 over two ranks).
TrainOptions parallel_options(const std::string& model) {
  TrainOptions o = small_options();
  o.model = model;
  o.pretrain_epochs = 2;
  o.grasp_epochs = 2;
  o.validation_share = 0.25;
  return o;
}

std::vector<std::size_t> eight() {
  return {0, 1, 2, 3, 4, 5, 6, 7};
}

// The root's temporary folder, the same path on every rank.
fs::path shared_dir(const std::string& name) {
  std::vector<double> pid{static_cast<double>(getpid())};
  Communicator::world().broadcast(pid);
  return fs::temp_directory_path() /
         ("vqg_data_parallel_" + std::to_string(static_cast<long>(pid[0]))) / name;
}

void expect_close(double parallel, double alone, double bound, const std::string& what) {
  EXPECT_LE(std::abs(parallel - alone), bound * std::max(1.0, std::abs(alone)))
      << what << ": " << parallel << " over the ranks, " << alone << " in one process";
}

void expect_same_training(const TrainOptions& options) {
  const data::CornellDataset& dataset = small_dataset();
  const Communicator& world = Communicator::world();
  const fs::path dir = shared_dir(options.model + std::to_string(options.model_options.size()));
  if (world.is_root()) fs::remove_all(dir);
  world.barrier();
  const TrainingRun alone = train_two_phase(dataset, eight(), options);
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
    if (world.size() == 1) EXPECT_EQ(p.mean_loss, a.mean_loss) << epoch;
  }
  const std::vector<float> weights = values_of(*parallel.model),
                           reference = values_of(*alone.model);
  ASSERT_EQ(weights.size(), reference.size());
  double largest = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    largest = std::max(largest, std::abs(static_cast<double>(reference[i])));
    difference = std::max(difference, std::abs(static_cast<double>(weights[i]) - reference[i]));
  }
  EXPECT_LE(difference, kWeightBound * largest) << "largest weight " << largest;
  if (world.size() == 1) EXPECT_EQ(weights, reference);
  std::cerr << options.model << " over " << world.size() << " ranks: largest weight difference "
            << difference << " (largest weight " << largest << ")\n";

  const std::vector<float> every_rank = world.gather_all(weights);
  for (int r = 1; r < world.size(); ++r)
    EXPECT_TRUE(std::equal(weights.begin(), weights.end(), every_rank.begin() + r * weights.size()))
        << "rank " << r << " holds other weights than rank 0";
  world.barrier();  // the root's files are written
  EXPECT_EQ(fs::exists(dir / kLastCheckpoint), world.is_root());
  EXPECT_EQ(fs::exists(dir / kHistoryFile), world.is_root());
}

class DataParallel : public OneThreadTest {};

TEST_F(DataParallel, Ggcnn2EndsWhereOneProcessEnds) {
  expect_same_training(parallel_options("ggcnn2"));
}

TEST_F(DataParallel, Rggcnn2WithCodeRestartsEndsWhereOneProcessEnds) {
  TrainOptions o = parallel_options("rggcnn2");
  o.model_options = R"({"vqvae": {"hidden_channels": 32, "num_codes": 64, "code_dim": 16,
                                  "restart_after": 1}})";
  expect_same_training(o);
}

TEST_F(DataParallel, Rggcnn2WithAnEmaCodebookEndsWhereOneProcessEnds) {
  TrainOptions o = parallel_options("rggcnn2");
  o.model_options = R"({"vqvae": {"hidden_channels": 32, "num_codes": 64, "code_dim": 16,
                                  "ema": true, "restart_after": 1}})";
  expect_same_training(o);
}

}  // namespace
}  // namespace vqgrasp::train
