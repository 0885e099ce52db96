// Parsing --split spellings into the images to score, and looking up held-out ids.
#include "vqgrasp/grasp/image_selection.hpp"

#include <map>

#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {

std::vector<std::size_t> select_images(const data::CornellDataset& dataset,
                                       const std::string& split) {
  return data::make_split(dataset, split).test;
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
