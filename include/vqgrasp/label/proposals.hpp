// Proposals of the labelling tool: a trained grasp network's top grasps on each image (the window
// of the detector's crop size about the image centre, as predict_grasp's default), and the height
// of the highest peak of its post-processed Q map, which orders the images to label next (the
// lower the peak, the less sure the network; docs/labelling.md). Each image is detected once and
// remembered; detections are serialised (one network, one at a time). They can be written as
// prediction files, to score them against existing labels.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/label/label_store.hpp"

namespace vqgrasp::label {

struct Proposal {
  grasp::GraspRectangle rectangle;  ///< image pixels, corners as Grasp::as_rectangle gives them
  double quality = 0.0;             ///< Q at its centre
};

struct ImageProposals {
  std::vector<Proposal> grasps;  ///< best first
  double peak = 0.0;             ///< the maximum of the post-processed Q map (near [0, 1] for
                                 ///< a trained network); NaN when unavailable
  std::string unavailable;       ///< why the network cannot look at the image ("" when it can)
};

class Proposer {
 public:
  /// `count` proposals an image at most. The checkpoint's errors as GraspDetector's.
  Proposer(const std::filesystem::path& checkpoint, int count);
  /// Uses `detector` as it is (its peaks.max_peaks is the number of proposals).
  explicit Proposer(std::shared_ptr<const detect::GraspDetector> detector);

  /// The image's proposals (detected on first use); none, with the reason, when the model needs
  /// depth and the image has none.
  ImageProposals propose(const LabelStore& store, const std::string& name) const;
  const detect::GraspDetector& detector() const { return *detector_; }

 private:
  std::shared_ptr<const detect::GraspDetector> detector_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, ImageProposals> cache_;
};

/// Writes every image's proposals to `out`/pcdNNNNgrasps.txt (best first; detect's prediction
/// files, which evaluate_iou --predictions scores; no file for an image the network cannot look
/// at) and returns how many files it wrote. FileError
/// when `out` lies inside the store's folder (the tool writes nothing there but label files).
int write_proposals(const LabelStore& store, const Proposer& proposer,
                    const std::filesystem::path& out);

}  // namespace vqgrasp::label
