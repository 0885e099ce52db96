// Parsing a split spec and building the split it names; the images an evaluation scores.
#include "vqgrasp/data/split_spec.hpp"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <vector>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
[[noreturn]] void bad(const std::string& spec, const std::string& why) {
  throw ValueError("split '" + spec + "': " + why +
                   " (expected all, image, object, kfold:K:I or kfold:K:I:S)");
}

int parse_int(const std::string& text, const std::string& spec) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') bad(spec, "'" + text + "' is not a whole number");
  return static_cast<int>(v);
}
}  // namespace

Split make_split(const GraspDataset& dataset, const std::string& spec) {
  const std::size_t n = dataset.size();
  if (spec == "all") {
    Split s;
    s.train.resize(n);
    std::iota(s.train.begin(), s.train.end(), 0);
    s.test = s.train;
    return s;
  }
  if (spec == "image") return split_image_wise(n);
  if (spec == "object") {
    return split_object_wise(dataset_objects(dataset));
  }
  if (spec.rfind("kfold:", 0) == 0) {
    std::vector<std::string> fields;
    for (std::size_t start = 6;;) {
      const std::size_t colon = spec.find(':', start);
      fields.push_back(spec.substr(start, colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
    if (fields.size() < 2 || fields.size() > 3) bad(spec, "a k-fold split needs K and I (and S)");
    const int k = parse_int(fields[0], spec);
    const int i = parse_int(fields[1], spec);
    if (k < 2 || static_cast<std::size_t>(k) > n)
      bad(spec, "K must lie in [2, " + std::to_string(n) + "] for this dataset");
    if (i < 0 || i >= k) bad(spec, "I must lie in [0, K)");
    std::optional<std::uint64_t> seed;
    if (fields.size() == 3) {
      const int s = parse_int(fields[2], spec);
      if (s < 0) bad(spec, "the shuffle seed S must not be negative");
      seed = static_cast<std::uint64_t>(s);
    }
    return k_fold(n, k, seed)[static_cast<std::size_t>(i)];
  }
  bad(spec, "unknown split");
}

std::vector<std::size_t> select_images(const GraspDataset& dataset, const std::string& split) {
  return make_split(dataset, split).test;
}

namespace {
// Every sample's position under its id and under its name.
std::map<std::string, std::size_t> positions_by_id(const GraspDataset& dataset) {
  std::map<std::string, std::size_t> position;
  for (std::size_t i = 0; i < dataset.size(); ++i)
    position[dataset[i].id] = position[dataset[i].name] = i;
  return position;
}
}  // namespace

std::vector<std::size_t> select_ids(const GraspDataset& dataset,
                                    const std::vector<std::string>& ids) {
  const std::map<std::string, std::size_t> position = positions_by_id(dataset);
  std::vector<std::size_t> out;
  for (const std::string& id : ids) {
    const auto it = position.find(id);
    if (it == position.end())
      throw ValueError("sample '" + id + "' is not in the dataset at " + dataset.root().string());
    out.push_back(it->second);
  }
  return out;
}

bool holds_any_id(const GraspDataset& dataset, const std::vector<std::string>& ids) {
  const std::map<std::string, std::size_t> position = positions_by_id(dataset);
  for (const std::string& id : ids)
    if (position.count(id) > 0) return true;
  return false;
}

}  // namespace vqgrasp::data
