// Running the detector on the chosen window.
#include "vqgrasp/detect/detection_window.hpp"

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {

Detection detect_in_window(const GraspDetector& detector, const cv::Mat& bgr, const cv::Mat& depth,
                           const DetectionWindow& window) {
  if (window.roi && window.centre)
    throw ValueError("detect_in_window: give a region of interest or a centre, not both");
  if (window.roi) return detector.detect(bgr, depth, *window.roi);
  if (window.centre) return detector.detect_at(bgr, depth, *window.centre);
  return detector.detect(bgr, depth);
}

}  // namespace vqgrasp::detect
