// predict_grasp: the best grasps a checkpoint finds in one image, as text or JSON (centre, angle,
// opening, jaw, quality, corners) and as an overlay PNG; a thin main over detect::GraspDetector.
// A Jacquard image (--dataset jacquard, or a file named <n>_<object>_RGB.png) is seen whole,
// resized to the network side, as Jacquard is framed; any other image through the window of
// --roi / --center, else the crop about its centre.
#include <iostream>
#include <nlohmann/json.hpp>

#include "detection_cli.hpp"
#include "tool_app.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/data/jacquard.hpp"
#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/grasp/grasp_report.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{"Detect grasps in one image with a trained checkpoint", "predict_grasp"};
  std::string image_path, overlay;
  tools::DetectionArgs args;
  int count = 1;
  bool json = false;
  app.add_option("image", image_path,
                 "the image (pcdNNNNr.png, <n>_<object>_RGB.png or any colour image)")
      ->required()
      ->check(CLI::ExistingFile);
  tools::add_detection_options(app, args, "depth image (float32 TIFF, metres) for depth models");
  app.add_option("--grasps", count, "how many grasps (best first)")->check(tools::at_least(1));
  app.add_option("--overlay", overlay, "write the image with the grasps and the maps here (PNG)");
  std::string dataset;
  app.add_option("--dataset", dataset,
                 "jacquard: look at the whole image; cornell: the crop about its centre "
                 "(default: jacquard for a file named <n>_<object>_RGB.png)")
      ->check(CLI::IsMember({"cornell", "jacquard"}));
  std::string precision;
  tools::add_precision_option(app, precision);
  app.add_flag("--json", json, "print one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    if (!precision.empty()) set_conv_precision(parse_conv_precision(precision));
    detect::DetectorOptions options;
    options.peaks.max_peaks = count;
    const detect::GraspDetector detector(tools::checkpoint_file(args.checkpoint), options);
    const cv::Mat image = tools::read_colour_image(image_path);
    detect::DetectionWindow window = tools::detection_window(args);
    const bool jacquard =
        dataset.empty() ? data::is_jacquard_image_name(image_path) : dataset == "jacquard";
    if (jacquard && !window.roi && !window.centre)
      window.roi = cv::Rect2d(0, 0, image.cols, image.rows);
    const detect::Detection detection =
        detect::detect_in_window(detector, image, tools::read_depth_image(args), window);
    if (!overlay.empty())
      tools::write_overlay(overlay, image, grasp::rectangles_of(detection.grasps), detection.maps);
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
