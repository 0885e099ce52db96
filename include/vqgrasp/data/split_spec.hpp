// A split written as text, as the tools take it and checkpoints store it: "all", "image"
// (first 90% train / last 10% test), "object" (by z.txt object list when the dataset has one, else
// by folder), "kfold:K:I" (fold I of K contiguous folds tests) or "kfold:K:I:S" (the same of
// the images shuffled with seed S). The same text gives the same split. Also the
// images an evaluation scores: the test part of such a split, or a list of held-out sample ids
// (as a training run records them).
#pragma once

#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/splits.hpp"

namespace vqgrasp::data {

/// The split `spec` names over `dataset`; "all" puts every sample in both train and test.
/// Throws ValueError naming the spec, what is wrong and the accepted forms when it is malformed.
Split make_split(const GraspDataset& dataset, const std::string& spec);

/// The test part of make_split(dataset, split): "all" is every image; "image" and "object" the
/// test part of split_image_wise / split_object_wise with their default 0.9 training fraction,
/// unshuffled; "kfold:K:I" fold I of k_fold(n, K) (contiguous folds), "kfold:K:I:S" fold I
/// of k_fold(n, K, S) (folds of images shuffled with seed S: the image-wise protocol). Positions in
/// dataset.samples(), sorted.
std::vector<std::size_t> select_images(const GraspDataset& dataset, const std::string& split);

/// The positions of the samples with these ids (Cornell "0100" or its name "pcd0100"; Jacquard
/// "0_<object>"), in the given order. ValueError naming the first id the dataset lacks.
std::vector<std::size_t> select_ids(const GraspDataset& dataset,
                                    const std::vector<std::string>& ids);

/// True when the dataset has a sample with one of these ids (or names): a checkpoint's held-out
/// list from another dataset has none.
bool holds_any_id(const GraspDataset& dataset, const std::vector<std::string>& ids);

}  // namespace vqgrasp::data
