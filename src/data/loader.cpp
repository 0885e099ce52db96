// The batch loader: a seeded order per epoch, worker threads preparing batches ahead, delivery
// in order.
#include "vqgrasp/data/loader.hpp"

#include <algorithm>
#include <string>

#include "seeds.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
std::size_t count_batches(std::size_t n, const LoaderOptions& o) {
  if (o.batch_size < 1 || o.workers < 1 || o.prefetch < 1)
    throw ValueError("BatchLoader: batch_size " + std::to_string(o.batch_size) + ", workers " +
                     std::to_string(o.workers) + " and prefetch " + std::to_string(o.prefetch) +
                     " must be at least 1");
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    throw ValueError("BatchLoader: shard " + std::to_string(o.shard_index) + " of " +
                     std::to_string(o.shard_count) + " does not exist");
  const auto b = static_cast<std::size_t>(o.batch_size);
  const std::size_t last = o.batches_per_epoch > 0 || o.drop_last || n % b == 0 ? b : n % b;
  if (std::min(b, last) < static_cast<std::size_t>(o.shard_count))
    throw ValueError("BatchLoader: a batch of " + std::to_string(std::min(b, last)) +
                     " samples cannot be shared by " + std::to_string(o.shard_count) +
                     " processes (each needs one at least): choose a batch size and sample "
                     "count that leave no smaller last batch, or fewer processes");
  if (o.batches_per_epoch > 0) return o.batches_per_epoch;
  return o.drop_last ? n / b : (n + b - 1) / b;
}

std::vector<const Sample*> samples_at(const GraspDataset& dataset,
                                      const std::vector<std::size_t>& indices) {
  std::vector<const Sample*> out;
  for (std::size_t i : indices) {
    if (i >= dataset.size())
      throw ValueError("BatchLoader: index " + std::to_string(i) + " is outside the dataset of " +
                       std::to_string(dataset.size()));
    out.push_back(&dataset[i]);
  }
  return out;
}

std::vector<std::size_t> places(std::size_t n) {
  std::vector<std::size_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = i;
  return out;
}
}  // namespace

BatchLoader::BatchLoader(const GraspDataset& dataset, std::vector<std::size_t> indices,
                         bool labelled, const LoaderOptions& options)
    : BatchLoader(samples_at(dataset, indices), indices, labelled, options) {}

BatchLoader::BatchLoader(std::vector<const Sample*> samples, bool labelled,
                         const LoaderOptions& options)
    : BatchLoader(samples, places(samples.size()), labelled, options) {}

BatchLoader::BatchLoader(std::vector<const Sample*> samples, std::vector<std::size_t> indices,
                         bool labelled, const LoaderOptions& options)
    : samples_(std::move(samples)),
      indices_(std::move(indices)),
      labelled_(labelled),
      options_(options),
      batch_count_(count_batches(samples_.size(), options)) {
  if (samples_.empty()) throw ValueError("BatchLoader: no samples");
  for (int w = 0; w < options.workers; ++w) workers_.emplace_back([this] { work(); });
}

BatchLoader::~BatchLoader() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void BatchLoader::start_epoch(int epoch) {
  const std::uint64_t epoch_seed =
      detail::stream_seed(options_.seed, static_cast<std::uint64_t>(epoch));
  // One pass, or as many passes (each shuffled anew) as a fixed-length epoch needs.
  const std::size_t wanted = options_.batches_per_epoch > 0
                                 ? batch_count_ * static_cast<std::size_t>(options_.batch_size)
                                 : samples_.size();
  std::vector<std::size_t> order;
  Generator rng(epoch_seed);
  while (order.size() < wanted) {
    std::vector<std::size_t> pass = places(samples_.size());
    if (options_.shuffle) rng.shuffle(pass);
    order.insert(order.end(), pass.begin(), pass.end());
  }
  order.resize(wanted);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    epoch_seed_ = epoch_seed;
    order_ = std::move(order);
    next_to_prepare_ = next_to_deliver_ = 0;
    ready_.clear();
    error_ = nullptr;
    started_ = true;
  }
  changed_.notify_all();
}

std::optional<Batch> BatchLoader::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!started_) throw ValueError("BatchLoader::next: call start_epoch first");
  if (next_to_deliver_ >= batch_count_) return std::nullopt;
  changed_.wait(lock, [&] { return error_ || ready_.count(next_to_deliver_) != 0; });
  if (error_) std::rethrow_exception(error_);
  Batch batch = std::move(ready_.at(next_to_deliver_));
  ready_.erase(next_to_deliver_++);
  lock.unlock();
  changed_.notify_all();  // room for one more batch ahead
  return batch;
}

void BatchLoader::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] {
      return stopping_ ||
             (started_ && !error_ && next_to_prepare_ < batch_count_ &&
              next_to_prepare_ < next_to_deliver_ + static_cast<std::size_t>(options_.prefetch));
    });
    if (stopping_) return;
    const std::size_t number = next_to_prepare_++;
    const std::uint64_t generation = generation_, seed = epoch_seed_;
    const std::size_t first = number * static_cast<std::size_t>(options_.batch_size);
    const std::size_t whole =
        std::min(order_.size(), first + static_cast<std::size_t>(options_.batch_size)) - first;
    const auto shard_row = [&](int shard) {
      return first + whole * static_cast<std::size_t>(shard) /
                         static_cast<std::size_t>(options_.shard_count);
    };
    const std::size_t begin = shard_row(options_.shard_index);
    const std::size_t end = shard_row(options_.shard_index + 1);
    const std::vector<std::size_t> members(order_.begin() + static_cast<std::ptrdiff_t>(begin),
                                           order_.begin() + static_cast<std::ptrdiff_t>(end));
    lock.unlock();
    std::optional<Batch> batch;
    std::exception_ptr failure;
    try {
      batch = make_batch(seed, begin, members);
      batch->whole_size = whole;
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    if (generation != generation_) continue;  // the epoch was restarted meanwhile
    if (failure)
      error_ = failure;
    else
      ready_.emplace(number, std::move(*batch));
    changed_.notify_all();
  }
}

Batch BatchLoader::make_batch(std::uint64_t epoch_seed, std::size_t first_position,
                              const std::vector<std::size_t>& members) const {
  const auto b = static_cast<std::int64_t>(members.size());
  Batch batch;
  for (const std::size_t place : members) batch.indices.push_back(indices_[place]);
  for (std::size_t k = 0; k < members.size(); ++k) {
    Generator rng(detail::stream_seed(epoch_seed, first_position + k));
    PreparedSample s = prepare_sample(*samples_[members[k]], options_.sample, labelled_, rng);
    const std::int64_t size = s.transform.output_size();
    const std::int64_t plane = size * size;
    if (k == 0) {
      batch.input =
          Tensor::zeros({b, static_cast<std::int64_t>(s.input.size()) / plane, size, size});
      if (labelled_)
        for (Tensor* t : {&batch.targets.quality, &batch.targets.cos2, &batch.targets.sin2,
                          &batch.targets.width})
          *t = Tensor::zeros({b, 1, size, size});
    }
    std::copy(s.input.begin(), s.input.end(),
              batch.input.data() +
                  static_cast<std::int64_t>(k) * static_cast<std::int64_t>(s.input.size()));
    if (labelled_) {
      const std::int64_t at = static_cast<std::int64_t>(k) * plane;
      copy_plane(s.targets.quality, batch.targets.quality.data() + at);
      copy_plane(s.targets.cos2, batch.targets.cos2.data() + at);
      copy_plane(s.targets.sin2, batch.targets.sin2.data() + at);
      copy_plane(s.targets.width, batch.targets.width.data() + at);
      batch.positives.push_back(std::move(s.positives));
    }
  }
  return batch;
}

}  // namespace vqgrasp::data
