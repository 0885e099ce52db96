// The batch loader on a small synthetic set: tensor shapes, epochs covering every sample once,
// the same batches whatever the number of workers, new orders per epoch, fixed-length epochs,
// image-only batches, and the shards of every batch for data-parallel training.
#include <gtest/gtest.h>

#include <set>

#include <cstdlib>
#include "vqgrasp/data/loader.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {

class Loader : public ::testing::Test {
 protected:
  // Every test runs in its own process: they share one small synthetic set through a cache
  // folder in the build tree, which also exercises the cache's atomic publication.
  static void SetUpTestSuite() {
    setenv("XDG_CACHE_HOME", VQG_BINARY_DIR "/tests/cache", 1);
    dataset_ = new GraspDataset(synthetic_dataset({5, 12}));
  }
  static void TearDownTestSuite() { delete dataset_; }
  static LoaderOptions small(int workers) {
    LoaderOptions o;
    o.batch_size = 5;
    o.workers = workers;
    o.seed = 3;
    o.sample.input = InputKind::kRgbd;
    o.sample.crop.crop_size = 240;
    o.sample.crop.output_size = 48;
    o.sample.crop.random_rotate = true;
    o.sample.crop.random_zoom = true;
    return o;
  }
  static std::vector<std::size_t> all() {
    std::vector<std::size_t> v(dataset_->size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
    return v;
  }
  static std::vector<Batch> epoch(BatchLoader& loader, int e) {
    loader.start_epoch(e);
    std::vector<Batch> out;
    while (auto b = loader.next()) out.push_back(std::move(*b));
    return out;
  }
  static GraspDataset* dataset_;
};
GraspDataset* Loader::dataset_ = nullptr;

bool same(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() && a.to_vector() == b.to_vector();
}
}  // namespace

TEST_F(Loader, BatchesHaveTheDocumentedShapesAndCoverTheEpochOnce) {
  BatchLoader loader(*dataset_, all(), true, small(2));
  EXPECT_EQ(loader.batches_per_epoch(), 3u);
  const std::vector<Batch> batches = epoch(loader, 0);
  ASSERT_EQ(batches.size(), 3u);
  EXPECT_EQ(batches[0].input.shape(), (Shape{5, 4, 48, 48}));
  EXPECT_EQ(batches[0].targets.quality.shape(), (Shape{5, 1, 48, 48}));
  EXPECT_EQ(batches[0].targets.width.shape(), (Shape{5, 1, 48, 48}));
  EXPECT_EQ(batches[2].input.shape(), (Shape{2, 4, 48, 48}));
  EXPECT_EQ(batches[2].positives.size(), 2u);
  std::multiset<std::size_t> seen;
  for (const Batch& b : batches) seen.insert(b.indices.begin(), b.indices.end());
  EXPECT_EQ(seen.size(), 12u);
  EXPECT_EQ(std::set<std::size_t>(seen.begin(), seen.end()).size(), 12u);
  float q = 0;
  for (float v : batches[0].targets.quality.to_vector()) q += v;
  EXPECT_GT(q, 0.0f);  // grasps are drawn
  LoaderOptions drop = small(1);
  drop.drop_last = true;
  EXPECT_EQ(BatchLoader(*dataset_, all(), true, drop).batches_per_epoch(), 2u);
}

// 7 batches of 5 from 12 samples: 35 positions, passes of 12, 12 and the first 11 of a third,
// each pass a new permutation, and every position its own augmentation.
TEST_F(Loader, FixedLengthEpochsCycleThroughFreshShuffles) {
  LoaderOptions o = small(2);
  o.batches_per_epoch = 7;
  BatchLoader loader(*dataset_, all(), true, o);
  EXPECT_EQ(loader.batches_per_epoch(), 7u);
  const std::vector<Batch> batches = epoch(loader, 0);
  ASSERT_EQ(batches.size(), 7u);
  std::vector<std::size_t> order;
  for (const Batch& b : batches) {
    EXPECT_EQ(b.indices.size(), 5u);
    order.insert(order.end(), b.indices.begin(), b.indices.end());
  }
  const std::set<std::size_t> first(order.begin(), order.begin() + 12),
      second(order.begin() + 12, order.begin() + 24), third(order.begin() + 24, order.end());
  EXPECT_EQ(first.size(), 12u);
  EXPECT_EQ(second.size(), 12u);
  EXPECT_EQ(third.size(), 11u);
  EXPECT_NE(std::vector<std::size_t>(order.begin(), order.begin() + 12),
            std::vector<std::size_t>(order.begin() + 12, order.begin() + 24));
  // The first pass is the one-pass epoch's order.
  BatchLoader one_pass(*dataset_, all(), true, small(1));
  EXPECT_EQ(epoch(one_pass, 0)[0].indices, batches[0].indices);
}

TEST_F(Loader, SameBatchesWhateverTheWorkersAndNewOrdersPerEpoch) {
  BatchLoader one(*dataset_, all(), true, small(1));
  BatchLoader three(*dataset_, all(), true, small(3));
  for (int e : {0, 1}) {
    const std::vector<Batch> a = epoch(one, e), b = epoch(three, e);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].indices, b[i].indices);
      EXPECT_TRUE(same(a[i].input, b[i].input));
      EXPECT_TRUE(same(a[i].targets.cos2, b[i].targets.cos2));
    }
  }
  EXPECT_NE(epoch(one, 0)[0].indices, epoch(one, 1)[0].indices);
  LoaderOptions other = small(1);
  other.seed = 4;
  BatchLoader reseeded(*dataset_, all(), true, other);
  EXPECT_NE(epoch(reseeded, 0)[0].indices, epoch(one, 0)[0].indices);
  LoaderOptions ordered = small(2);
  ordered.shuffle = false;
  BatchLoader plain(*dataset_, {3, 1, 2}, true, ordered);
  EXPECT_EQ(epoch(plain, 7)[0].indices, (std::vector<std::size_t>{3, 1, 2}));
}

TEST_F(Loader, RestartingAnEpochMidwayGivesItFromTheStart) {
  BatchLoader loader(*dataset_, all(), true, small(2));
  loader.start_epoch(0);
  const Batch first = *loader.next();
  const std::vector<Batch> again = epoch(loader, 0);
  EXPECT_EQ(again[0].indices, first.indices);
  EXPECT_TRUE(same(again[0].input, first.input));
}

TEST_F(Loader, UnlabelledBatchesHoldImagesOnly) {
  LoaderOptions o = small(2);
  o.sample.input = InputKind::kRgb;
  BatchLoader loader(*dataset_, {0, 1, 2, 3}, false, o);
  const std::vector<Batch> batches = epoch(loader, 0);
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].input.shape(), (Shape{4, 3, 48, 48}));
  EXPECT_FALSE(batches[0].targets.quality.defined());
  EXPECT_TRUE(batches[0].positives.empty());
}

// A loader of samples from anywhere (phase 1's training images and the images without labels)
// gives the batches a loader of the same dataset indices gives, in the same order with the same
// augmentation, and names each sample by its place in the list.
TEST_F(Loader, SamplesFromAnywhereBatchLikeTheirDatasetIndices) {
  const std::vector<std::size_t> picked{7, 2, 9, 4, 11, 0};
  std::vector<const Sample*> samples;
  for (const std::size_t i : picked) samples.push_back(&(*dataset_)[i]);
  for (const bool labelled : {true, false}) {
    BatchLoader by_index(*dataset_, picked, labelled, small(2));
    BatchLoader by_sample(samples, labelled, small(1));
    const std::vector<Batch> a = epoch(by_index, 1), b = epoch(by_sample, 1);
    ASSERT_EQ(a.size(), 2u);
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_TRUE(same(a[k].input, b[k].input)) << k;
      EXPECT_EQ(a[k].whole_size, b[k].whole_size);
      ASSERT_EQ(a[k].indices.size(), b[k].indices.size());
      for (std::size_t j = 0; j < a[k].indices.size(); ++j)
        EXPECT_EQ(a[k].indices[j], picked.at(b[k].indices[j])) << k << " " << j;
      if (labelled) {
        EXPECT_TRUE(same(a[k].targets.quality, b[k].targets.quality)) << k;
      }
    }
  }
  EXPECT_THROW(BatchLoader(std::vector<const Sample*>{}, false, small(1)), ValueError);
}

TEST_F(Loader, BadArgumentsAndWorkerErrorsAreReported) {
  EXPECT_THROW(BatchLoader(*dataset_, {}, true, small(1)), ValueError);
  EXPECT_THROW(BatchLoader(*dataset_, {99}, true, small(1)), ValueError);
  LoaderOptions zero = small(1);
  zero.batch_size = 0;
  EXPECT_THROW(BatchLoader(*dataset_, all(), true, zero), ValueError);
  BatchLoader loader(*dataset_, all(), true, small(1));
  EXPECT_THROW(loader.next(), ValueError);  // before start_epoch
  LoaderOptions bad_crop = small(1);
  bad_crop.sample.crop.crop_size = -1;
  BatchLoader failing(*dataset_, all(), true, bad_crop);
  failing.start_epoch(0);
  EXPECT_THROW(failing.next(), ValueError);
}

// Three shards of every batch (12 samples in batches of 5: 5, 5, 2 is refused; 4, 4, 4 split
// 1 + 1 + 2) are, side by side in shard order, the whole batches of one loader: the same samples,
// inputs and targets; each knows the whole batch's size.
TEST_F(Loader, ShardsOfEveryBatchMakeUpTheWholeBatch) {
  LoaderOptions o = small(1);
  o.shard_count = 3;
  EXPECT_THROW(BatchLoader(*dataset_, all(), true, o), ValueError);  // a last batch of 2
  o.batch_size = 4;
  o.shard_count = 1;
  BatchLoader whole(*dataset_, all(), true, o);
  const std::vector<Batch> expected = epoch(whole, 2);
  o.shard_count = 3;
  std::vector<std::vector<Batch>> shards;
  for (o.shard_index = 0; o.shard_index < 3; ++o.shard_index) {
    BatchLoader shard(*dataset_, all(), true, o);
    shards.push_back(epoch(shard, 2));
  }
  for (std::size_t b = 0; b < expected.size(); ++b) {
    std::vector<std::size_t> indices;
    std::vector<float> input, quality, width;
    for (const auto& shard : shards) {
      const Batch& part = shard.at(b);
      EXPECT_EQ(part.whole_size, 4u);
      indices.insert(indices.end(), part.indices.begin(), part.indices.end());
      for (const auto& [values, tensor] :
           {std::pair{&input, part.input}, std::pair{&quality, part.targets.quality},
            std::pair{&width, part.targets.width}}) {
        const std::vector<float> v = tensor.to_vector();
        values->insert(values->end(), v.begin(), v.end());
      }
    }
    EXPECT_EQ(shards[0].at(b).indices.size(), 1u);
    EXPECT_EQ(shards[2].at(b).indices.size(), 2u);
    EXPECT_EQ(indices, expected[b].indices);
    EXPECT_EQ(input, expected[b].input.to_vector());
    EXPECT_EQ(quality, expected[b].targets.quality.to_vector());
    EXPECT_EQ(width, expected[b].targets.width.to_vector());
  }
  o.shard_index = 3;
  EXPECT_THROW(BatchLoader(*dataset_, all(), true, o), ValueError);
}
}  // namespace vqgrasp::data
