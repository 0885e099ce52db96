// Parsing a split spec and building the split it names.
#include "vqgrasp/data/split_spec.hpp"

#include <filesystem>
#include <numeric>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
[[noreturn]] void bad(const std::string& spec) {
  throw ValueError("split '" + spec + "': expected all, image, object or kfold:K:I (0 <= I < K)");
}
}  // namespace

Split make_split(const CornellDataset& dataset, const std::string& spec) {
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
    const std::filesystem::path list = dataset.root() / "z.txt";
    return split_object_wise(object_ids(dataset, std::filesystem::exists(list) ? list : ""));
  }
  if (spec.rfind("kfold:", 0) == 0) {
    int k = 0, i = 0;
    char tail = 0;
    if (std::sscanf(spec.c_str(), "kfold:%d:%d%c", &k, &i, &tail) != 2 || k < 2 || i < 0 || i >= k)
      bad(spec);
    return k_fold(n, k).at(static_cast<std::size_t>(i));
  }
  bad(spec);
}

}  // namespace vqgrasp::data
