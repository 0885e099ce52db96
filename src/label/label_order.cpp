// Folder, uncertainty and random orders of the images to label.
#include "vqgrasp/label/label_order.hpp"

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/detect/uncertainty.hpp"
#include "vqgrasp/label/refusal.hpp"

namespace vqgrasp::label {

LabelOrder parse_label_order(const std::string& text) {
  if (text == "folder") return LabelOrder::kFolder;
  if (text == "uncertainty") return LabelOrder::kUncertainty;
  if (text == "random") return LabelOrder::kRandom;
  throw Refusal(RefusalKind::kBadRequest,
                "unknown order '" + text + "' (folder, uncertainty or random)");
}

std::string to_string(LabelOrder order) {
  switch (order) {
    case LabelOrder::kFolder:
      return "folder";
    case LabelOrder::kUncertainty:
      return "uncertainty";
    case LabelOrder::kRandom:
      return "random";
  }
  return "folder";
}

std::vector<std::size_t> label_order(const std::vector<bool>& labelled,
                                     const std::vector<double>& peaks, LabelOrder order,
                                     std::uint64_t seed) {
  std::vector<std::size_t> all(labelled.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  if (order == LabelOrder::kFolder) return all;
  if (order == LabelOrder::kUncertainty && peaks.size() != labelled.size())
    throw ValueError("label_order: " + std::to_string(peaks.size()) + " peaks for " +
                     std::to_string(labelled.size()) + " images");
  std::vector<std::size_t> open, done;
  for (const std::size_t i : all) (labelled[i] ? done : open).push_back(i);
  if (order == LabelOrder::kUncertainty)
    detect::sort_least_sure_first(open, peaks);
  else
    Generator(seed).shuffle(open);
  open.insert(open.end(), done.begin(), done.end());
  return open;
}

}  // namespace vqgrasp::label
