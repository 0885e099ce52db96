// Locating and reading per-image prediction files.
#include "vqgrasp/detect/prediction_files.hpp"

#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {

std::string prediction_file_name(const std::string& id) {
  return "pcd" + id + "grasps.txt";
}

PredictionFolder::PredictionFolder(std::filesystem::path dir) : root_(std::move(dir)) {
  if (!std::filesystem::is_directory(root_))
    throw FileError(root_.string(), "not a folder of prediction files");
}

std::filesystem::path PredictionFolder::find(const std::string& id,
                                             const std::string& folder) const {
  const std::string name = prediction_file_name(id);
  if (!folder.empty() && std::filesystem::is_regular_file(root_ / folder / name))
    return root_ / folder / name;
  if (std::filesystem::is_regular_file(root_ / name)) return root_ / name;
  return {};
}

std::optional<std::vector<grasp::GraspRectangle>> PredictionFolder::read(
    const std::string& id, const std::string& folder) const {
  const std::filesystem::path file = find(id, folder);
  if (file.empty()) return std::nullopt;
  return data::read_rectangle_file(file).rectangles;
}

}  // namespace vqgrasp::detect
