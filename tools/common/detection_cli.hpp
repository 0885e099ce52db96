// The detection half that predict_grasp and plan_grasp share, so that both find the same grasps
// in the same image: the options that choose the checkpoint, the depth image and the window
// (--checkpoint, --depth, --roi, --center), reading the image files, running the detector on the
// window, and writing the overlay PNG.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::tools {

struct DetectionArgs {
  std::string checkpoint;
  std::string depth;   ///< a float32 TIFF in metres, or empty
  std::string roi;     ///< "x,y,w,h" or empty
  std::string centre;  ///< "x,y" or empty
};

/// The checkpoint file `path` names: a train_rggcnn2 run folder means its best.safetensors.
std::filesystem::path checkpoint_file(const std::string& path);

/// Adds --checkpoint (required), --depth (described by `depth_help`), --roi and --center.
void add_detection_options(CLI::App& app, DetectionArgs& args, const std::string& depth_help);

/// The window --roi or --center ask for (UsageError for malformed numbers).
detect::DetectionWindow detection_window(const DetectionArgs& args);

/// The colour image (FileError naming the file when it is not a readable image).
cv::Mat read_colour_image(const std::string& path);
/// The --depth image, or an empty matrix without one.
cv::Mat read_depth_image(const DetectionArgs& args);

/// The image with `grasps` (best first) and the maps beside it, as a PNG at `path`.
void write_overlay(const std::string& path, const cv::Mat& image,
                   const std::vector<grasp::GraspRectangle>& grasps,
                   const grasp::DetectionMaps& maps);

}  // namespace vqgrasp::tools
