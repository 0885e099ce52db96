// What a perfect grasp network would let GraspDetector find in an image whose true grasps are
// known (the simulated tabletop): the true rectangles drawn as the four target maps a network is
// trained to predict, in the detector's centred window, then post-processed and read out at their
// peaks exactly as GraspDetector does, and mapped back to image coordinates. It stands in for a
// trained network in the simulated check of the chain, so the check measures the geometry from
// the detector's output to the arm, not a network's accuracy.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/grasp/detect.hpp"
#include "vqgrasp/grasp/post_process.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::robot {

struct GroundTruthDetectorOptions {
  int crop_size = 300;  ///< the window about the image centre; the maps have this size too
  grasp::PostProcessOptions post_process;
  grasp::PeakOptions peaks;
};

/// `truths` in image coordinates of an image of `image_size`.
detect::Detection ground_truth_detection(const std::vector<grasp::GraspRectangle>& truths,
                                         const cv::Size& image_size,
                                         const GroundTruthDetectorOptions& options = {});

}  // namespace vqgrasp::robot
