// The target maps of the true grasps, through GraspDetector's post-processing and peak search.
#include "vqgrasp/robot/ground_truth_detection.hpp"

#include "vqgrasp/data/crop.hpp"
#include "vqgrasp/grasp/target_maps.hpp"

namespace vqgrasp::robot {

detect::Detection ground_truth_detection(const std::vector<grasp::GraspRectangle>& truths,
                                         const cv::Size& image_size,
                                         const GroundTruthDetectorOptions& options) {
  data::CropOptions window;
  window.crop_size = options.crop_size;
  const data::CropTransform crop({(image_size.width - 1) / 2.0, (image_size.height - 1) / 2.0},
                                 image_size, window);
  std::vector<grasp::GraspRectangle> in_window;
  for (const grasp::GraspRectangle& r : truths) in_window.push_back(crop.apply(r));
  const grasp::TargetMaps targets =
      grasp::draw_targets(in_window, cv::Size(crop.output_size(), crop.output_size()));
  detect::Detection detection;
  detection.maps = grasp::post_process(
      grasp::network_targets(targets, options.post_process.width_scale), options.post_process);
  detection.image_to_maps = crop.matrix();
  detection.grasps = grasp::detect_grasps(detection.maps, options.peaks, crop.matrix());
  return detection;
}

}  // namespace vqgrasp::robot
