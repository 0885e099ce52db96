// Which images of a dataset an evaluation scores: every image, the test part of an image-wise,
// object-wise or k-fold split, or a list of held-out sample ids (as a training run records them).
#pragma once

#include <string>
#include <vector>

#include "vqgrasp/data/cornell.hpp"

namespace vqgrasp::grasp {

/// "all"; "image" and "object" (the test part of data::split_image_wise /
/// data::split_object_wise with their default 0.9 training fraction, unshuffled);
/// "kfold:K:I" (fold I of data::k_fold(n, K), 0 <= I < K). Positions in dataset.samples(),
/// sorted. ValueError naming the accepted spellings for anything else (see data::make_split).
std::vector<std::size_t> select_images(const data::CornellDataset& dataset,
                                       const std::string& split);

/// The positions of the samples with these ids ("0100" or "pcd0100"), in the given order.
/// ValueError naming the first id the dataset lacks.
std::vector<std::size_t> select_ids(const data::CornellDataset& dataset,
                                    const std::vector<std::string>& ids);

}  // namespace vqgrasp::grasp
