// Proposals from a grasp network, detected once per image.
#include "vqgrasp/label/proposals.hpp"

#include <opencv2/imgcodecs.hpp>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::label {
namespace {
std::shared_ptr<const detect::GraspDetector> make_detector(const std::filesystem::path& checkpoint,
                                                           int count) {
  if (count < 1) throw ValueError("the number of proposals must be at least 1");
  detect::DetectorOptions options;
  options.peaks.max_peaks = count;
  return std::make_shared<const detect::GraspDetector>(checkpoint, options);
}
}  // namespace

Proposer::Proposer(const std::filesystem::path& checkpoint, int count)
    : Proposer(make_detector(checkpoint, count)) {}

Proposer::Proposer(std::shared_ptr<const detect::GraspDetector> detector)
    : detector_(std::move(detector)) {}

ImageProposals Proposer::propose(const LabelStore& store, const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (const auto it = cache_.find(name); it != cache_.end()) return it->second;
  const std::string bytes = store.image_bytes(name);
  const cv::Mat bgr = cv::imdecode(
      cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
      cv::IMREAD_COLOR);
  if (bgr.empty()) throw FileError(store.image(name).files.rgb.string(), "cannot decode the image");
  cv::Mat depth;
  if (data::needs_depth(detector_->input())) {
    if (!store.has_depth(name))
      throw ValueError("the checkpoint's model needs depth and " + name + " has none");
    depth = store.depth(name);
  }
  const detect::Detection detection = detector_->detect(bgr, depth);
  ImageProposals out;
  for (const grasp::DetectedGrasp& g : detection.grasps)
    out.grasps.push_back({g.grasp.as_rectangle(), g.quality});
  double peak = 0.0;
  cv::minMaxLoc(detection.maps.quality, nullptr, &peak);
  out.peak = peak;
  cache_.emplace(name, out);
  return out;
}

}  // namespace vqgrasp::label
