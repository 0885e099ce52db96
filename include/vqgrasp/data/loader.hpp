// Batches of prepared samples as tensors, made by worker threads ahead of use so training does not
// wait on decoding. The order of an epoch and every sample's augmentation follow from (seed,
// epoch, position) alone, so batches are the same whatever the number of workers.
//
//   input    [B, C, S, S]  C = input_channels(kind), S = the crop's output size
//   targets  quality, cos2, sin2, width: [B, 1, S, S] each (labelled loaders only; undefined
//            otherwise)
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "vqgrasp/core/tensor.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/sample_prep.hpp"
#include "vqgrasp/grasp/network_maps.hpp"

namespace vqgrasp::data {

struct LoaderOptions {
  int batch_size = 8;
  bool shuffle = true;     ///< a new seeded order each epoch; else the given order
  bool drop_last = false;  ///< leave out a last, smaller batch
  /// When > 0, every epoch has exactly this many full batches, drawn from successive shuffles
  /// of the samples (each with fresh augmentation), as dougsm/ggcnn's fixed-length epochs; 0:
  /// one pass over the samples.
  std::size_t batches_per_epoch = 0;
  std::uint64_t seed = 0;
  int workers = 2;   ///< threads preparing batches (>= 1)
  int prefetch = 4;  ///< batches prepared ahead of the one being used (>= 1)
  /// Processes sharing every batch (data-parallel training): this loader prepares only the
  /// contiguous rows [B r / N, B (r + 1) / N) of each batch of B, r = shard_index, N =
  /// shard_count. Order and augmentation stay those of the whole batch.
  int shard_index = 0;
  int shard_count = 1;
  SampleOptions sample;
};

struct Batch {
  /// The samples' dataset indices (of this shard), in order; their places in the list a loader
  /// of samples was given.
  std::vector<std::size_t> indices;
  std::size_t whole_size = 0;  ///< samples in the whole batch, every shard's together
  Tensor input;
  grasp::NetworkMaps<Tensor> targets;                         ///< labelled loaders only
  std::vector<std::vector<grasp::GraspRectangle>> positives;  ///< per sample, output pixels
};

class BatchLoader {
 public:
  /// `dataset` must outlive the loader. `labelled` false gives images only (for unlabelled
  /// samples). Throws ValueError for an empty index list or bad options, or when a batch would
  /// have fewer samples than shards.
  BatchLoader(const GraspDataset& dataset, std::vector<std::size_t> indices, bool labelled,
              const LoaderOptions& options);
  /// The same over samples from anywhere (each must outlive the loader), the batches' indices
  /// being their places in `samples`: a dataset's images and its unlabelled ones together.
  BatchLoader(std::vector<const Sample*> samples, bool labelled, const LoaderOptions& options);
  ~BatchLoader();
  BatchLoader(const BatchLoader&) = delete;
  BatchLoader& operator=(const BatchLoader&) = delete;

  std::size_t batches_per_epoch() const { return batch_count_; }
  /// Starts (or restarts) epoch `epoch`: its order is set and workers begin preparing.
  void start_epoch(int epoch);
  /// The next batch of the epoch, or nothing at its end. Rethrows a worker's error.
  std::optional<Batch> next();

 private:
  void work();
  /// The batch of `members`, the first at position `first_position` of the epoch.
  Batch make_batch(std::uint64_t epoch_seed, std::size_t first_position,
                   const std::vector<std::size_t>& members) const;

  BatchLoader(std::vector<const Sample*> samples, std::vector<std::size_t> indices, bool labelled,
              const LoaderOptions& options);

  const std::vector<const Sample*> samples_;
  const std::vector<std::size_t> indices_;  ///< what a batch reports for each of samples_
  const bool labelled_;
  const LoaderOptions options_;
  const std::size_t batch_count_;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool stopping_ = false;
  bool started_ = false;
  std::uint64_t generation_ = 0;  ///< bumped by start_epoch; stale work is dropped
  std::uint64_t epoch_seed_ = 0;
  std::vector<std::size_t> order_;  ///< places in samples_
  std::size_t next_to_prepare_ = 0;
  std::size_t next_to_deliver_ = 0;
  std::map<std::size_t, Batch> ready_;
  std::exception_ptr error_;
  std::vector<std::thread> workers_;
};

}  // namespace vqgrasp::data
