// The Q peak of a detection and the least-sure-first order, of given peaks or of a dataset's
// images.
#include "vqgrasp/detect/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/progress.hpp"

namespace vqgrasp::detect {

double quality_peak(const Detection& detection) {
  double peak = 0.0;
  cv::minMaxLoc(detection.maps.quality, nullptr, &peak);
  return peak;
}

void sort_least_sure_first(std::vector<std::size_t>& items, const std::vector<double>& peaks) {
  for (const std::size_t i : items)
    if (i >= peaks.size())
      throw ValueError("sort_least_sure_first: item " + std::to_string(i) + " of " +
                       std::to_string(peaks.size()) + " peaks");
  const auto key = [&](std::size_t i) {  // no peak (NaN): after every image with one
    return std::isnan(peaks[i]) ? std::numeric_limits<double>::infinity() : peaks[i];
  };
  std::stable_sort(items.begin(), items.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
}

std::vector<std::size_t> least_sure_first(const GraspDetector& detector,
                                          const data::GraspDataset& dataset,
                                          std::vector<std::size_t> indices) {
  std::vector<double> peaks(dataset.size(), std::numeric_limits<double>::quiet_NaN());
  ProgressLine progress("uncertainty", static_cast<std::int64_t>(indices.size()));
  std::int64_t done = 0;
  for (const std::size_t i : indices) {
    const data::Sample& sample = dataset[i];
    const cv::Mat image = data::load_image(sample);
    const cv::Mat depth =
        data::needs_depth(detector.input()) ? data::load_depth(sample) : cv::Mat();
    peaks[i] =
        quality_peak(sample.framing == data::Framing::kWholeImage
                         ? detector.detect(image, depth, cv::Rect2d(0, 0, image.cols, image.rows))
                         : detector.detect(image, depth));
    progress.update(++done);
  }
  progress.finish();
  sort_least_sure_first(indices, peaks);
  return indices;
}

}  // namespace vqgrasp::detect
