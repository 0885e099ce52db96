// What a grasping dataset (Cornell or Jacquard) holds, per folder and in total: images, valid
// positive and negative rectangles, rectangles dropped for NaN, incomplete samples, image sizes,
// and the spread of grasp openings, jaw sizes and angles; and its two reports, as text and as JSON
// (cornell_info prints them; cornell_info takes either kind).
#pragma once

#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"

namespace vqgrasp::data {

struct Counts {
  int images = 0;
  int positive = 0;
  int negative = 0;
  int dropped_nan_positive = 0;
  int dropped_nan_negative = 0;
  int incomplete = 0;
};

/// Minimum, maximum, mean and standard deviation of n values (all 0 when n = 0).
struct Spread {
  int n = 0;
  double min = 0, max = 0, mean = 0, stddev = 0;
};

struct DatasetSummary {
  Counts total;
  int objects = 0;  ///< distinct objects as the "object" split sees them (data::dataset_objects)
  std::map<std::string, Counts>
      folders;  ///< "01", ...; samples directly in the dataset folder under its name
  std::map<std::string, int> image_sizes;  ///< "640x480" -> number of images
  Spread opening;                          ///< positive rectangles' gripper opening, pixels
  Spread jaw;                              ///< positive rectangles' jaw size, pixels
  Spread angle_degrees;                    ///< positive rectangles' angle, degrees in [-90, 90)
  std::vector<int> angle_histogram;        ///< 6 bins of 30 degrees from -90
};

DatasetSummary summarise(const GraspDataset& dataset);

/// One compact JSON object: {"path", "dataset" ("cornell" or "jacquard"), "images", "grasps"
/// (positive rectangles: one per Jacquard line, duplicates kept), "objects", "dropped" (NaN
/// rectangles or lines left out), "total", "folders": {name: counts}, "image_sizes",
/// "opening_px", "jaw_px", "angle_deg", "angle_histogram_30deg_from_-90",
/// "incomplete_samples": [{"id", "folder", "missing"}]}, counts as {"images", "positive",
/// "negative", "dropped_nan_positive", "dropped_nan_negative", "incomplete"} and spreads as
/// {"n", "min", "max", "mean", "stddev"}.
std::string summary_json(const GraspDataset& dataset, const DatasetSummary& summary);

/// The same as a table per folder and lines of spreads, histogram and incomplete samples.
std::string summary_text(const GraspDataset& dataset, const DatasetSummary& summary);

/// Width and height from a PNG file's header (without decoding it); FileError if not a PNG.
cv::Size png_size(const std::filesystem::path& path);

}  // namespace vqgrasp::data
