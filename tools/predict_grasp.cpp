// predict_grasp: the best grasps a checkpoint finds in one image, as text or JSON (centre, angle,
// opening, jaw, quality, corners) and as an overlay PNG; a thin main over detect::GraspDetector.
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tool_app.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/grasp/grasp_report.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/support/error.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{"Detect grasps in one image with a trained checkpoint", "predict_grasp"};
  std::string image_path, checkpoint, depth_path, roi, centre, overlay;
  int count = 1;
  bool json = false;
  app.add_option("image", image_path, "the image (pcdNNNNr.png or any colour image)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--checkpoint", checkpoint, "a grasp model checkpoint (.safetensors)")->required();
  app.add_option("--depth", depth_path, "depth image (float32 TIFF, metres) for depth models");
  auto* roi_option = app.add_option("--roi", roi, "x,y,w,h: crop the square about this region");
  app.add_option("--center", centre, "x,y: crop the window about this point (default: centre)")
      ->excludes(roi_option);
  app.add_option("--grasps", count, "how many grasps (best first)")->check(CLI::PositiveNumber);
  app.add_option("--overlay", overlay, "write the image with the grasps and the maps here (PNG)");
  app.add_flag("--json", json, "print one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    detect::DetectorOptions options;
    options.peaks.max_peaks = count;
    const detect::GraspDetector detector(checkpoint, options);
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
    if (image.empty()) throw FileError(image_path, "not a readable image");
    const cv::Mat depth = depth_path.empty() ? cv::Mat() : data::read_depth_tiff(depth_path);
    detect::Detection detection;
    if (!roi.empty()) {
      const std::vector<double> r = tools::parse_number_list(roi, "--roi", 4);
      detection = detector.detect(image, depth, cv::Rect2d(r[0], r[1], r[2], r[3]));
    } else if (!centre.empty()) {
      const std::vector<double> c = tools::parse_number_list(centre, "--center", 2);
      detection = detector.detect_at(image, depth, {c[0], c[1]});
    } else {
      detection = detector.detect(image, depth);
    }
    if (!overlay.empty()) {
      const cv::Mat panel =
          grasp::overlay_panel(image, {}, grasp::rectangles_of(detection.grasps), detection.maps);
      if (!cv::imwrite(overlay, panel)) throw FileError(overlay, "cannot write");
    }
    if (json)
      std::cout << nlohmann::ordered_json{{"image", image_path},
                                          {"grasps", nlohmann::ordered_json::parse(
                                                         grasp::grasps_json(detection.grasps))}}
                       .dump()
                << "\n";
    else if (detection.grasps.empty())
      std::cout << "no grasp above the quality threshold\n";
    else
      std::cout << grasp::grasps_text(detection.grasps);
    return 0;
  });
}
