// One image of a grasping dataset, whatever the dataset (Cornell or Jacquard): its files, its
// positive (and, for Cornell, negative) rectangles, what its reader dropped, and how it is
// framed for the network; and the loading of its image and depth, which happens on demand.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::data {

/// The files of one sample; optional ones are empty paths when absent.
struct SampleFiles {
  std::filesystem::path rgb;          ///< Cornell pcdNNNNr.png; Jacquard <n>_<object>_RGB.png
  std::filesystem::path positive;     ///< Cornell pcdNNNNcpos.txt; Jacquard _grasps.txt
  std::filesystem::path negative;     ///< Cornell pcdNNNNcneg.txt (optional); Jacquard none
  std::filesystem::path depth;        ///< Cornell d.tiff; Jacquard _perfect_depth.tiff or
                                      ///< _stereo_depth.tiff (optional)
  std::filesystem::path point_cloud;  ///< Cornell pcdNNNN.txt (optional); Jacquard none
  std::filesystem::path mask;         ///< Jacquard _mask.png (optional); Cornell none
};

/// How the network's square window is taken from the sample's image.
enum class Framing {
  kAboutGrasps,  ///< Cornell (GGCNN): a crop_size window about the positives' mean centre
  kWholeImage,   ///< Jacquard (GGCNN): the whole image, resized to the network side
};

struct Sample {
  std::string id;      ///< Cornell: the digits of the file names ("0100"); Jacquard "<n>_<object>"
  std::string folder;  ///< Cornell "01" ... or ""; Jacquard the object id (its folder)
  std::string name;    ///< the image as people name it: "pcd0100", "0_1a9fa4c2..."
  SampleFiles files;
  std::vector<grasp::GraspRectangle> positives;
  std::vector<grasp::GraspRectangle> negatives;
  int dropped_nan_positive = 0;
  int dropped_nan_negative = 0;
  Framing framing = Framing::kAboutGrasps;
};

/// An id that has some files but lacks a required one.
struct IncompleteSample {
  std::string id;
  std::string folder;
  std::string missing;  ///< Cornell "r.png", "cpos.txt" or "r.png, cpos.txt"; Jacquard
                        ///< "RGB.png", "grasps.txt" or both
};

/// What a dataset reader found: complete samples, sorted, and incomplete ones.
struct DatasetContents {
  std::vector<Sample> samples;
  std::vector<IncompleteSample> incomplete;
  /// The incomplete ids that have their image but no labels file yet (an image still to be
  /// labelled), as samples without rectangles, sorted: a cascade's phase 1 learns from them.
  std::vector<Sample> unlabelled;
};

/// The id that names an image across folders, as a sweep cell's per-image outcomes name it:
/// "<folder>/<name>" ("10/pcd1005"), or the name alone without a folder.
std::string image_id(const std::string& folder, const std::string& name);
inline std::string image_id(const Sample& sample) {
  return image_id(sample.folder, sample.name);
}

/// The sample's image as OpenCV reads it: CV_8UC3 in B, G, R order. FileError when unreadable.
cv::Mat load_image(const Sample& sample);

/// The sample's depth in metres (CV_32FC1, holes inpainted): from its depth TIFF when present,
/// else from the point cloud (sized like the image). FileError when the sample has neither.
cv::Mat load_depth(const Sample& sample);

}  // namespace vqgrasp::data
