// Train/test splits of a dataset's sorted samples (image-wise, object-wise, k-fold) and the
// labelled/unlabelled partition of a training set by the labelled ratio n1 / (n1 + n2).
// Indices refer to GraspDataset::samples(); every returned list is sorted.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/data/dataset.hpp"

namespace vqgrasp::data {

struct Split {
  std::vector<std::size_t> train;
  std::vector<std::size_t> test;
};

/// The first floor(train_fraction * n) samples train, the rest test; with a seed, the order is
/// shuffled first. Requires train_fraction in [0, 1].
Split split_image_wise(std::size_t n, double train_fraction = 0.9,
                       std::optional<std::uint64_t> shuffle_seed = std::nullopt);

/// Like split_image_wise over objects: object_of_sample[i] names the object of sample i; the
/// first floor(train_fraction * objects) objects (in order of first appearance, or shuffled)
/// train. Requires at least two objects.
Split split_object_wise(const std::vector<std::string>& object_of_sample,
                        double train_fraction = 0.9,
                        std::optional<std::uint64_t> shuffle_seed = std::nullopt);

/// The object of each sample: from a Cornell z.txt style list (lines "<image id> <object id> ...";
/// the image id as digits, with or without "pcd") when `object_list` is given, else the folder.
/// FileError naming the list when a sample is missing from it or a line is malformed.
std::vector<std::string> object_ids(const GraspDataset& dataset,
                                    const std::filesystem::path& object_list = {});

/// The object of each sample as the "object" split takes it: from the dataset's own z.txt when
/// it has one, else the folder (Cornell's two-digit folders, Jacquard's object folders).
std::vector<std::string> dataset_objects(const GraspDataset& dataset);

/// k folds of contiguous (or, with a seed, shuffled) samples, sizes differing by at most one;
/// split i tests on fold i and trains on the rest. Requires 2 <= k <= n.
std::vector<Split> k_fold(std::size_t n, int k,
                          std::optional<std::uint64_t> shuffle_seed = std::nullopt);

/// The first `count` of `items` in one seeded order (the items sorted, then shuffled with
/// `seed`), and the rest; both sorted. Requires count <= items.size().
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> seeded_split(
    const std::vector<std::size_t>& items, std::size_t count, std::uint64_t seed);

struct Partition {
  std::vector<std::size_t> labelled;
  std::vector<std::size_t> unlabelled;  ///< used for their images only
};

/// n1 = max(1, round(ratio * n)) of `train` are labelled. The choice follows one order of
/// `train`: the images of `first` as given, then the others in a seeded order; so it is
/// deterministic and nested (the labelled set at 0.3 holds the one at 0.1). ValueError for a
/// ratio outside (0, 1], an empty `train`, or an image of `first` that is not in `train`.
Partition partition_labelled(const std::vector<std::size_t>& train, double ratio,
                             std::uint64_t seed, const std::vector<std::size_t>& first = {});

}  // namespace vqgrasp::data
