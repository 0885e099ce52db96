// Example: detect grasps in an image with a trained checkpoint through
// vqgrasp::detect::GraspDetector.
//   detect_grasps CHECKPOINT IMAGE [N]
// prints the N best grasps (centre, angle, opening, jaw, quality) in the image's coordinates.
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <vqgrasp/detect/detector.hpp>
#include <vqgrasp/support/error.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: detect_grasps CHECKPOINT IMAGE [N]\n";
    return 2;
  }
  try {
    vqgrasp::detect::DetectorOptions options;
    options.peaks.max_peaks = argc > 3 ? std::atoi(argv[3]) : 1;
    const vqgrasp::detect::GraspDetector detector(argv[1], options);
    const cv::Mat image = cv::imread(argv[2], cv::IMREAD_COLOR);
    if (image.empty()) {
      std::cerr << "cannot read " << argv[2] << "\n";
      return 1;
    }
    // An RGB model needs no depth; the window is the image's centre 300 x 300.
    const vqgrasp::detect::Detection detection = detector.detect(image);
    for (const vqgrasp::grasp::DetectedGrasp& d : detection.grasps)
      std::cout << "centre " << d.grasp.centre << " angle " << d.grasp.angle << " rad, opening "
                << d.grasp.opening << " px, jaw " << d.grasp.jaw << " px, quality " << d.quality
                << "\n";
    if (detection.grasps.empty()) std::cout << "no grasp above the threshold\n";
    return 0;
  } catch (const vqgrasp::Error& e) {
    std::cerr << "detect_grasps: " << e.what() << "\n";
    return 1;
  }
}
