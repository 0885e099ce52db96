// The order in which the labelling page offers images: the folder's (by id), the unlabelled ones
// the network is least sure of first (lowest Q peak, see proposals.hpp), or the unlabelled ones in
// a seeded random order, the alternative the uncertainty order is to be measured against. In the
// last two, the labelled images follow in the folder's order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vqgrasp::label {

enum class LabelOrder { kFolder, kUncertainty, kRandom };

/// "folder", "uncertainty" or "random"; Refusal kBadRequest for anything else.
LabelOrder parse_label_order(const std::string& text);
std::string to_string(LabelOrder order);

/// Indices of the images in the order. `labelled[i]` says whether image i is labelled;
/// `peaks[i]` is its Q peak (read for kUncertainty only, for the unlabelled images; ties keep
/// the folder's order, NaN, no peak, comes last); `seed` drives kRandom (core's portable Generator,
/// so the order is the same on every machine). Requires peaks.size() == labelled.size() for
/// kUncertainty.
std::vector<std::size_t> label_order(const std::vector<bool>& labelled,
                                     const std::vector<double>& peaks, LabelOrder order,
                                     std::uint64_t seed);

}  // namespace vqgrasp::label
