// Image-wise, object-wise and k-fold splits, and the labelled-ratio partition.
#include "vqgrasp/data/splits.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_set>

#include "text_lines.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
std::vector<std::size_t> order(std::size_t n, std::optional<std::uint64_t> seed) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  if (seed) {
    Generator rng(*seed);
    rng.shuffle(idx);
  }
  return idx;
}

std::size_t train_count(std::size_t n, double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw ValueError("train fraction " + std::to_string(fraction) + " is outside [0, 1]");
  return static_cast<std::size_t>(std::floor(fraction * static_cast<double>(n) + 1e-9));
}

std::vector<std::size_t> sorted(std::vector<std::size_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Numeric value of an image id ("0100", "pcd0100", "100" -> 100); -1 when not digits.
long image_number(std::string_view token) {
  if (token.substr(0, 3) == "pcd") token.remove_prefix(3);
  if (token.empty() || token.size() > 9) return -1;
  long v = 0;
  for (char c : token) {
    if (c < '0' || c > '9') return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}
}  // namespace

Split split_image_wise(std::size_t n, double train_fraction,
                       std::optional<std::uint64_t> shuffle_seed) {
  const std::vector<std::size_t> idx = order(n, shuffle_seed);
  const auto cut = idx.begin() + static_cast<std::ptrdiff_t>(train_count(n, train_fraction));
  return {sorted({idx.begin(), cut}), sorted({cut, idx.end()})};
}

Split split_object_wise(const std::vector<std::string>& object_of_sample, double train_fraction,
                        std::optional<std::uint64_t> shuffle_seed) {
  std::vector<std::string> objects;
  std::map<std::string, std::size_t> rank;
  for (const std::string& o : object_of_sample)
    if (rank.emplace(o, objects.size()).second) objects.push_back(o);
  if (objects.size() < 2)
    throw ValueError("an object-wise split needs at least two objects, found " +
                     std::to_string(objects.size()));
  const std::vector<std::size_t> object_order = order(objects.size(), shuffle_seed);
  std::vector<bool> trains(objects.size(), false);
  const std::size_t n_train = train_count(objects.size(), train_fraction);
  for (std::size_t i = 0; i < n_train; ++i) trains[object_order[i]] = true;
  Split split;
  for (std::size_t i = 0; i < object_of_sample.size(); ++i)
    (trains[rank.at(object_of_sample[i])] ? split.train : split.test).push_back(i);
  return split;
}

std::vector<std::string> object_ids(const GraspDataset& dataset,
                                    const std::filesystem::path& object_list) {
  std::vector<std::string> ids;
  if (object_list.empty()) {
    for (const Sample& s : dataset.samples()) ids.push_back(s.folder);
    return ids;
  }
  const std::string name = object_list.string();
  const std::string text = detail::read_text_file(object_list);
  std::map<long, std::string> object_of_image;
  const std::vector<std::string_view> lines = detail::split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string_view> tokens = detail::split_tokens(lines[i]);
    if (tokens.empty()) continue;
    const long image = image_number(tokens[0]);
    if (tokens.size() < 2 || image < 0)
      throw FileError(name, "expected \"<image id> <object id> ...\"", static_cast<long>(i) + 1);
    object_of_image[image] = std::string(tokens[1]);
  }
  for (const Sample& s : dataset.samples()) {
    const auto it = object_of_image.find(image_number(s.id));
    if (it == object_of_image.end()) throw FileError(name, "no object id for sample " + s.id);
    ids.push_back(it->second);
  }
  return ids;
}

std::vector<std::string> dataset_objects(const GraspDataset& dataset) {
  const std::filesystem::path list = dataset.root() / "z.txt";
  return object_ids(dataset, std::filesystem::exists(list) ? list : "");
}

std::vector<Split> k_fold(std::size_t n, int k, std::optional<std::uint64_t> shuffle_seed) {
  if (k < 2 || static_cast<std::size_t>(k) > n)
    throw ValueError("k_fold: k = " + std::to_string(k) + " needs 2 <= k <= " + std::to_string(n));
  const std::vector<std::size_t> idx = order(n, shuffle_seed);
  std::vector<Split> folds(static_cast<std::size_t>(k));
  const std::size_t kk = static_cast<std::size_t>(k);
  for (std::size_t f = 0; f < kk; ++f) {
    const std::size_t begin = f * n / kk, end = (f + 1) * n / kk;
    for (std::size_t i = 0; i < n; ++i)
      (i >= begin && i < end ? folds[f].test : folds[f].train).push_back(idx[i]);
    folds[f].test = sorted(folds[f].test);
    folds[f].train = sorted(folds[f].train);
  }
  return folds;
}

Partition partition_labelled(const std::vector<std::size_t>& train, double ratio,
                             std::uint64_t seed, const std::vector<std::size_t>& first) {
  if (!(ratio > 0.0 && ratio <= 1.0))
    throw ValueError("labelled ratio " + std::to_string(ratio) + " is outside (0, 1]");
  if (train.empty()) throw ValueError("partition_labelled: the training set is empty");
  const auto n1 = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::llround(ratio * static_cast<double>(train.size()))));
  const std::vector<std::size_t> items = sorted(train);
  std::vector<std::size_t> queue;  // the order of labelling: `first`, then the seeded order
  std::unordered_set<std::size_t> queued;
  for (const std::size_t i : first) {
    if (!std::binary_search(items.begin(), items.end(), i))
      throw ValueError("partition_labelled: image " + std::to_string(i) +
                       " to label first is not a training image");
    if (queued.insert(i).second) queue.push_back(i);
  }
  std::vector<std::size_t> shuffled = items;
  Generator(seed).shuffle(shuffled);
  for (const std::size_t i : shuffled)
    if (queued.count(i) == 0) queue.push_back(i);
  const auto cut = queue.begin() + static_cast<std::ptrdiff_t>(n1);
  return {sorted({queue.begin(), cut}), sorted({cut, queue.end()})};
}

std::pair<std::vector<std::size_t>, std::vector<std::size_t>> seeded_split(
    const std::vector<std::size_t>& items, std::size_t count, std::uint64_t seed) {
  if (count > items.size())
    throw ValueError("seeded_split: " + std::to_string(count) + " of " +
                     std::to_string(items.size()) + " items");
  std::vector<std::size_t> shuffled = sorted(items);
  Generator rng(seed);
  rng.shuffle(shuffled);
  const auto cut = shuffled.begin() + static_cast<std::ptrdiff_t>(count);
  return {sorted({shuffled.begin(), cut}), sorted({cut, shuffled.end()})};
}

}  // namespace vqgrasp::data
