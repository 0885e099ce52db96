// A grasping dataset of either kind the library reads (Cornell, Jacquard) behind one type: the
// kind is detected from the folder's layout or given, and the one constructor here is the only
// place that chooses a reader, so every tool and the training take either kind alike.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vqgrasp/data/sample.hpp"

namespace vqgrasp::data {

enum class DatasetKind { kCornell, kJacquard };

/// "cornell" or "jacquard".
std::string to_string(DatasetKind kind);
/// ValueError naming `text` and the accepted names.
DatasetKind parse_dataset_kind(const std::string& text);

/// Jacquard's two depth images: the rendered one (no holes) or the simulated stereo one (holes
/// at -1, inpainted when loaded).
enum class JacquardDepth { kPerfect, kStereo };

struct DatasetOptions {
  std::optional<DatasetKind> kind;  ///< nothing: detect it from the folder
  JacquardDepth jacquard_depth = JacquardDepth::kPerfect;
};

/// Jacquard when `dir` holds object folders with <n>_<object>_grasps.txt or _RGB.png files and
/// no Cornell pcdNNNN file; Cornell otherwise (so an empty or wrong folder gets Cornell's
/// errors). FileError when `dir` is no folder.
DatasetKind detect_dataset_kind(const std::filesystem::path& dir);

/// The split a dataset is split by when none is asked for: "image" for Cornell (GGCNN's
/// image-wise split), "object" for Jacquard (its object folders).
std::string default_split(DatasetKind kind);

class GraspDataset {
 public:
  /// Reads `dir` with the reader of `options.kind` (detected when not given); the readers'
  /// errors (FileError naming the file and line) pass through.
  explicit GraspDataset(const std::filesystem::path& dir, const DatasetOptions& options = {});

  const std::filesystem::path& root() const { return root_; }
  DatasetKind kind() const { return kind_; }
  std::size_t size() const { return samples_.size(); }
  const Sample& operator[](std::size_t i) const { return samples_.at(i); }
  const std::vector<Sample>& samples() const { return samples_; }
  const std::vector<IncompleteSample>& incomplete() const { return incomplete_; }
  /// The images that have no labels file yet, as samples without rectangles (see
  /// DatasetContents): not among the samples, so no split reaches them; phase 1 reads them.
  const std::vector<Sample>& unlabelled() const { return unlabelled_; }

 private:
  std::filesystem::path root_;
  DatasetKind kind_;
  std::vector<Sample> samples_;
  std::vector<IncompleteSample> incomplete_;
  std::vector<Sample> unlabelled_;
};

}  // namespace vqgrasp::data
