// Shared detection options and image files of predict_grasp and plan_grasp.
#include "detection_cli.hpp"

#include <opencv2/imgcodecs.hpp>

#include "tool_app.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::tools {

std::filesystem::path checkpoint_file(const std::string& path) {
  return std::filesystem::is_directory(path) ? std::filesystem::path(path) / "best.safetensors"
                                             : std::filesystem::path(path);
}

void add_detection_options(CLI::App& app, DetectionArgs& args, const std::string& depth_help) {
  app.add_option("--checkpoint", args.checkpoint,
                 "a grasp model checkpoint (.safetensors), or a train_rggcnn2 run folder (its "
                 "best.safetensors)")
      ->required();
  app.add_option("--depth", args.depth, depth_help);
  auto* roi = app.add_option("--roi", args.roi, "x,y,w,h: crop the square about this region");
  app.add_option("--center", args.centre, "x,y: crop the window about this point (default: centre)")
      ->excludes(roi);
}

detect::DetectionWindow detection_window(const DetectionArgs& args) {
  detect::DetectionWindow window;
  if (!args.roi.empty()) {
    const std::vector<double> r = parse_number_list(args.roi, "--roi", 4);
    window.roi = cv::Rect2d(r[0], r[1], r[2], r[3]);
  }
  if (!args.centre.empty()) {
    const std::vector<double> c = parse_number_list(args.centre, "--center", 2);
    window.centre = cv::Point2d(c[0], c[1]);
  }
  return window;
}

cv::Mat read_colour_image(const std::string& path) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw FileError(path, "not a readable image");
  return image;
}

cv::Mat read_depth_image(const DetectionArgs& args) {
  return args.depth.empty() ? cv::Mat() : data::read_depth_tiff(args.depth);
}

void write_overlay(const std::string& path, const cv::Mat& image,
                   const std::vector<grasp::GraspRectangle>& grasps,
                   const grasp::DetectionMaps& maps) {
  const cv::Mat panel = grasp::overlay_panel(image, {}, grasps, maps);
  io::write_png(path, panel);
}

}  // namespace vqgrasp::tools
