// The choice of a dataset's reader, from its kind given or detected.
#include "vqgrasp/data/dataset.hpp"

#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/jacquard.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace fs = std::filesystem;

std::string to_string(DatasetKind kind) {
  return kind == DatasetKind::kCornell ? "cornell" : "jacquard";
}

DatasetKind parse_dataset_kind(const std::string& text) {
  if (text == "cornell") return DatasetKind::kCornell;
  if (text == "jacquard") return DatasetKind::kJacquard;
  throw ValueError("unknown dataset kind \"" + text + "\" (expected cornell or jacquard)");
}

DatasetKind detect_dataset_kind(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "not a folder");
  try {
    return !looks_like_cornell(dir) && looks_like_jacquard(dir) ? DatasetKind::kJacquard
                                                                : DatasetKind::kCornell;
  } catch (const fs::filesystem_error& e) {
    throw FileError(e.path1().string(), std::string("cannot list folder: ") + e.code().message());
  }
}

std::string default_split(DatasetKind kind) {
  return kind == DatasetKind::kCornell ? "image" : "object";
}

GraspDataset::GraspDataset(const fs::path& dir, const DatasetOptions& options)
    : root_(dir), kind_(options.kind ? *options.kind : detect_dataset_kind(dir)) {
  DatasetContents contents = kind_ == DatasetKind::kCornell
                                 ? read_cornell_folder(dir)
                                 : read_jacquard_folder(dir, options.jacquard_depth);
  samples_ = std::move(contents.samples);
  incomplete_ = std::move(contents.incomplete);
  unlabelled_ = std::move(contents.unlabelled);
}

}  // namespace vqgrasp::data
