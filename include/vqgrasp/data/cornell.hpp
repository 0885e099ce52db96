// A Cornell grasping dataset as it ships: samples pcdNNNNr.png + pcdNNNNcpos.txt (pcdNNNNcneg.txt,
// pcdNNNNd.tiff and the pcdNNNN.txt point cloud optional) found in DIR or in its two-digit
// subfolders (01 ... 10; other subfolders are ignored), sorted by id. Rectangle files are parsed
// when the dataset is opened; images and depth are read on demand.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::data {

/// The files of one sample; optional ones are empty paths when absent.
struct SampleFiles {
  std::filesystem::path rgb;          ///< pcdNNNNr.png
  std::filesystem::path positive;     ///< pcdNNNNcpos.txt
  std::filesystem::path negative;     ///< pcdNNNNcneg.txt (optional)
  std::filesystem::path depth;        ///< pcdNNNNd.tiff (optional)
  std::filesystem::path point_cloud;  ///< pcdNNNN.txt (optional)
};

struct Sample {
  std::string id;      ///< the digits of the file names, e.g. "0100"
  std::string folder;  ///< "01" ... or "" for a sample directly in the dataset folder
  SampleFiles files;
  std::vector<grasp::GraspRectangle> positives;
  std::vector<grasp::GraspRectangle> negatives;
  int dropped_nan_positive = 0;
  int dropped_nan_negative = 0;
};

/// An id that has some files but lacks its image or its positive rectangle file.
struct IncompleteSample {
  std::string id;
  std::string folder;
  std::string missing;  ///< "r.png", "cpos.txt" or "r.png, cpos.txt"
};

class CornellDataset {
 public:
  /// Scans `dir` and parses every rectangle file. Throws FileError when `dir` is no folder, when
  /// an id appears in two folders (naming both files) or when a rectangle file is malformed.
  explicit CornellDataset(const std::filesystem::path& dir);

  const std::filesystem::path& root() const { return root_; }
  std::size_t size() const { return samples_.size(); }
  const Sample& operator[](std::size_t i) const { return samples_.at(i); }
  const std::vector<Sample>& samples() const { return samples_; }
  const std::vector<IncompleteSample>& incomplete() const { return incomplete_; }

 private:
  std::filesystem::path root_;
  std::vector<Sample> samples_;
  std::vector<IncompleteSample> incomplete_;
};

/// The sample's image as OpenCV reads it: CV_8UC3 in B, G, R order. FileError when unreadable.
cv::Mat load_image(const Sample& sample);

/// The sample's depth in metres (CV_32FC1, holes inpainted): from d.tiff when present, else from
/// the point cloud (sized like the image). FileError when the sample has neither.
cv::Mat load_depth(const Sample& sample);

}  // namespace vqgrasp::data
