// A contact sheet: thumbnails of samples in a grid with their rectangles drawn (positives green,
// negatives red) and their ids, to check by eye that the rectangles sit on the objects.
#pragma once

#include <opencv2/core.hpp>

#include "vqgrasp/data/dataset.hpp"

namespace vqgrasp::data {

struct ContactSheetOptions {
  int max_samples = 20;  ///< the first samples of the dataset
  int columns = 4;
  double scale = 0.5;  ///< thumbnail size relative to the image
};

/// A CV_8UC3 (B, G, R) image; an empty dataset gives a small blank sheet.
cv::Mat contact_sheet(const GraspDataset& dataset, const ContactSheetOptions& options = {});

}  // namespace vqgrasp::data
