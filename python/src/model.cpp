// Loading a model and reading the detection window's keywords.
#include "model.hpp"

#include <pybind11/pybind11.h>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::python {

Model load_model(const std::filesystem::path& path, const detect::DetectorOptions& options) {
  pybind11::gil_scoped_release release;
  return {path, options, std::make_shared<const detect::GraspDetector>(path, options)};
}

detect::DetectionWindow window_of(const std::optional<std::vector<double>>& roi,
                                  const std::optional<std::vector<double>>& center) {
  detect::DetectionWindow window;
  if (roi) {
    if (roi->size() != 4) throw ValueError("roi: expected (x, y, w, h)");
    window.roi = cv::Rect2d((*roi)[0], (*roi)[1], (*roi)[2], (*roi)[3]);
  }
  if (center) {
    if (center->size() != 2) throw ValueError("center: expected (x, y)");
    window.centre = cv::Point2d((*center)[0], (*center)[1]);
  }
  return window;
}

}  // namespace vqgrasp::python
