// The label files of a Cornell-layout folder as the labelling tool sees them: the images found
// (labelled or not: an image without pcdNNNNcpos.txt is unlabelled), each image's positive and
// negative rectangles with a version (a digest of both files' bytes), and saving them atomically
// in Cornell's format unless the files changed since the version the caller loaded. Every file it
// touches is one of the folder's images found at start, resolved and checked to lie inside the
// folder each time (a symlink out is refused); it writes pcdNNNNcpos.txt and pcdNNNNcneg.txt only.
#pragma once

#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/data/sample.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::label {

/// One image's labels as read from its files.
struct ImageLabels {
  std::vector<grasp::GraspRectangle> positives;
  std::vector<grasp::GraspRectangle> negatives;
  int dropped_nan = 0;    ///< rectangles of the files left out for a NaN vertex
  std::string version;    ///< digest of both files' bytes ("absent" for a missing file)
  bool labelled = false;  ///< pcdNNNNcpos.txt exists
};

class LabelStore {
 public:
  /// Scans `folder` as data::read_cornell_folder does (DIR and its two-digit subfolders); images
  /// lacking only cpos.txt are the unlabelled ones. FileError when `folder` is no folder or
  /// holds no image, or as the reader's (a malformed rectangle file, a duplicate id).
  explicit LabelStore(const std::filesystem::path& folder);

  const std::filesystem::path& folder() const { return folder_; }
  /// The images, sorted by id; positive and negative lists as found at start (see labels()).
  const std::vector<data::Sample>& images() const { return images_; }
  /// The image of `name` ("pcd0100"); Refusal kNotFound for any other text.
  const data::Sample& image(const std::string& name) const;

  /// The image's files read now. Refusal kForbidden when one resolves outside the folder.
  ImageLabels labels(const std::string& name) const;
  /// The size of the image's picture (read once). FileError when unreadable.
  cv::Size image_size(const std::string& name) const;
  /// The bytes of the image's r.png, checked to lie inside the folder.
  std::string image_bytes(const std::string& name) const;
  /// Whether the image has depth (d.tiff or a point cloud).
  bool has_depth(const std::string& name) const;
  /// Its depth in metres (data::load_depth), checked to lie inside the folder.
  cv::Mat depth(const std::string& name) const;

  /// Writes both label files atomically and returns the new version. Refusal kConflict (its
  /// message naming the current version) when the files' version is not `expected_version`:
  /// another tab or program changed them since they were loaded. Thread-safe.
  std::string save(const std::string& name, const std::vector<grasp::GraspRectangle>& positives,
                   const std::vector<grasp::GraspRectangle>& negatives,
                   const std::string& expected_version);

 private:
  /// `path` resolved; Refusal kForbidden unless it lies inside the folder.
  std::filesystem::path confined(const std::filesystem::path& path) const;

  std::filesystem::path folder_;  // canonical
  std::vector<data::Sample> images_;
  mutable std::mutex mutex_;             // saves, and the size cache
  mutable std::vector<cv::Size> sizes_;  // by index of images_; empty() until read
};

/// The file names of an image's label files: folder/pcdNNNNcpos.txt and cneg.txt beside its
/// picture.
std::filesystem::path positive_file(const data::Sample& image);
std::filesystem::path negative_file(const data::Sample& image);

}  // namespace vqgrasp::label
