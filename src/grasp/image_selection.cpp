// Parsing --split spellings into the images to score, and looking up held-out ids.
#include "vqgrasp/grasp/image_selection.hpp"

#include <cstdlib>
#include <map>

#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {
namespace {

[[noreturn]] void bad_split(const std::string& split, const std::string& why) {
  throw UsageError("--split '" + split + "': " + why +
                   " (expected all, image, object or kfold:K:I)");
}

int parse_int(const std::string& text, const std::string& split) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') bad_split(split, "'" + text + "' is not a whole number");
  return static_cast<int>(v);
}

}  // namespace

std::vector<std::size_t> select_images(const data::CornellDataset& dataset,
                                       const std::string& split) {
  const std::size_t n = dataset.size();
  if (split == "all") {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  if (split == "image") return data::split_image_wise(n).test;
  if (split == "object") return data::split_object_wise(data::object_ids(dataset)).test;
  if (split.rfind("kfold:", 0) == 0) {
    const std::string rest = split.substr(6);
    const std::size_t colon = rest.find(':');
    if (colon == std::string::npos) bad_split(split, "a k-fold split needs K and I");
    const int k = parse_int(rest.substr(0, colon), split);
    const int i = parse_int(rest.substr(colon + 1), split);
    if (k < 2 || static_cast<std::size_t>(k) > n)
      bad_split(split, "K must lie in [2, " + std::to_string(n) + "] for this dataset");
    if (i < 0 || i >= k) bad_split(split, "I must lie in [0, K)");
    return data::k_fold(n, k)[static_cast<std::size_t>(i)].test;
  }
  bad_split(split, "unknown split");
}

std::vector<std::size_t> select_ids(const data::CornellDataset& dataset,
                                    const std::vector<std::string>& ids) {
  std::map<std::string, std::size_t> position;
  for (std::size_t i = 0; i < dataset.size(); ++i) position[dataset[i].id] = i;
  std::vector<std::size_t> out;
  for (const std::string& id : ids) {
    const std::string digits = id.rfind("pcd", 0) == 0 ? id.substr(3) : id;
    const auto it = position.find(digits);
    if (it == position.end())
      throw ValueError("sample '" + id + "' is not in the dataset at " + dataset.root().string());
    out.push_back(it->second);
  }
  return out;
}

}  // namespace vqgrasp::grasp
