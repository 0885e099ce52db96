// Proposals from a grasp network, detected once per image.
#include "vqgrasp/label/proposals.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/detect/prediction_files.hpp"
#include "vqgrasp/detect/uncertainty.hpp"
#include "vqgrasp/support/atomic_file.hpp"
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
    if (!store.has_depth(name)) {
      ImageProposals none;
      none.peak = std::numeric_limits<double>::quiet_NaN();
      none.unavailable = "the checkpoint's model needs depth and " + name + " has none";
      return cache_.emplace(name, none).first->second;
    }
    depth = store.depth(name);
  }
  const detect::Detection detection = detector_->detect(bgr, depth);
  ImageProposals out;
  for (const grasp::DetectedGrasp& g : detection.grasps)
    out.grasps.push_back({g.grasp.as_rectangle(), g.quality});
  out.peak = detect::quality_peak(detection);
  cache_.emplace(name, out);
  return out;
}

int write_proposals(const LabelStore& store, const Proposer& proposer,
                    const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(out));
  const fs::path& folder = store.folder();
  if (std::mismatch(folder.begin(), folder.end(), resolved.begin(), resolved.end()).first ==
      folder.end())
    throw FileError(out.string(), "lies inside the labelled folder " + folder.string() +
                                      ", where nothing but label files is written");
  fs::create_directories(out);
  int written = 0;
  for (const data::Sample& image : store.images()) {
    const ImageProposals proposals = proposer.propose(store, image.name);
    if (!proposals.unavailable.empty()) continue;
    std::vector<grasp::GraspRectangle> rectangles;
    for (const Proposal& p : proposals.grasps) rectangles.push_back(p.rectangle);
    write_text_atomically(out / detect::prediction_file_name(image.id),
                          data::format_rectangle_file(rectangles));
    ++written;
  }
  return written;
}

}  // namespace vqgrasp::label
