// A split written as text, as the tools take it and checkpoints store it: "all", "image"
// (first 90% train / last 10% test), "object" (by z.txt object list when the dataset has one, else
// by folder), or "kfold:K:I" (fold I of K tests). The same text gives the same split.
#pragma once

#include <string>

#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/splits.hpp"

namespace vqgrasp::data {

/// The split `spec` names over `dataset`; "all" puts every sample in both train and test.
/// Throws ValueError naming the spec, what is wrong and the accepted forms when it is malformed.
Split make_split(const CornellDataset& dataset, const std::string& spec);

}  // namespace vqgrasp::data
