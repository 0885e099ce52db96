// The Python module's model: a loaded GraspDetector with the file and options it came from, shared
// by every Python object that holds it (detections from several threads use one detector).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/detect/detector.hpp"

namespace vqgrasp::python {

struct Model {
  std::filesystem::path path;
  detect::DetectorOptions asked;  ///< the options load() was given, before the checkpoint's
  std::shared_ptr<const detect::GraspDetector> detector;
};

/// Loads `path` with `options` (the GIL released while the file is read).
Model load_model(const std::filesystem::path& path, const detect::DetectorOptions& options);

/// The window the roi=(x, y, w, h) or center=(x, y) keywords ask for (ValueError for another
/// count of numbers).
detect::DetectionWindow window_of(const std::optional<std::vector<double>>& roi,
                                  const std::optional<std::vector<double>>& center);

}  // namespace vqgrasp::python
