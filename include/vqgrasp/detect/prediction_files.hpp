// A folder of grasp predictions in Cornell's rectangle format, one file per image named
// pcdNNNNgrasps.txt (best grasp first), either all in the folder or in subfolders that mirror
// the dataset's (01 ... 10). Rows with a NaN vertex are dropped as the Cornell reader drops them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::detect {

/// "pcd0100grasps.txt" for id "0100".
std::string prediction_file_name(const std::string& id);

class PredictionFolder {
 public:
  /// FileError when `dir` is not a folder.
  explicit PredictionFolder(std::filesystem::path dir);

  const std::filesystem::path& root() const { return root_; }
  /// The file for sample `id` of dataset subfolder `folder` ("" for none): root/folder/name,
  /// else root/name; empty when neither exists.
  std::filesystem::path find(const std::string& id, const std::string& folder) const;
  /// The predictions of that file, best first; nullopt when there is no file. FileError (naming
  /// the file and line) when it is malformed.
  std::optional<std::vector<grasp::GraspRectangle>> read(const std::string& id,
                                                         const std::string& folder) const;

 private:
  std::filesystem::path root_;
};

}  // namespace vqgrasp::detect
