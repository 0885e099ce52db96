// GraspDetector: a trained grasp network behind one call. It loads a checkpoint, crops a square
// window from an image (its centre, a given region of interest, or a given centre point),
// normalises it as in training, runs the network, post-processes the four maps as GGCNN does and
// returns the best grasps in the image's own coordinates.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/data/crop.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/grasp/detect.hpp"
#include "vqgrasp/grasp/post_process.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/model.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {

/// Where detect_sample centres a Cornell sample's window.
enum class WindowPlacement {
  kMeanCentre,      ///< the mean of the positive rectangles' corners (grasp::mean_centre)
  kRoundedCorners,  ///< as dougsm/ggcnn and skumra (grasp::rounded_corner_centre)
};

struct DetectorOptions {
  /// Side of the square window taken from the image; 0: the checkpoint's (its metadata
  /// "crop_size", written by train_rggcnn2), else 300.
  int crop_size = 0;
  /// Side of the network input the window is resized to; 0: the checkpoint's ("input_size"),
  /// else the crop side.
  int input_size = 0;
  /// Its width_scale 0: the checkpoint's ("width_scale"), else grasp::kDefaultWidthScale.
  grasp::PostProcessOptions post_process{0.0};
  /// The factor detection multiplies the width scale by; 0: the checkpoint's
  /// ("width_calibration", which training finds on its validation images), else 1
  /// (none).
  double width_calibration = 0;
  grasp::PeakOptions peaks;  ///< peaks.max_peaks is the number of grasps returned
  WindowPlacement window = WindowPlacement::kMeanCentre;
};

/// An option given to the detector (a size, the width scale) differs from the one the model was
/// trained with; the message names both values. Tools report it as a usage error.
class TrainingMismatch : public ValueError {
 public:
  using ValueError::ValueError;
};

/// One image's detection.
struct Detection {
  std::vector<grasp::DetectedGrasp> grasps;  ///< in image coordinates, best first
  grasp::DetectionMaps maps;                 ///< post-processed, input_size x input_size
  cv::Matx23d image_to_maps;                 ///< image pixels -> map pixels (the crop transform)
};

class GraspDetector {
 public:
  /// Loads a checkpoint of a grasp model (ggcnn, ggcnn2, grconvnet3, rggcnn, rggcnn2) and the
  /// preprocessing it was trained with (data/preprocessing.hpp). FileError or ValueError naming
  /// the file when it cannot be read or is not a grasp model, when its input kind does not fit the
  /// model or its normalisation is unknown; TrainingMismatch when a size or width scale given in
  /// `options` differs from the one the model was trained with.
  explicit GraspDetector(const std::filesystem::path& checkpoint,
                         const DetectorOptions& options = {});
  /// Uses `model` as it is (put in evaluation mode).
  explicit GraspDetector(std::shared_ptr<models::GraspModel> model,
                         const DetectorOptions& options = {});

  /// rgb, depth or rgbd, from the model's input channels (3, 1, 4).
  data::InputKind input() const { return input_; }
  const DetectorOptions& options() const { return options_; }
  /// The checkpoint's metadata (default values for a model given directly).
  const models::CheckpointInfo& info() const { return info_; }

  /// `bgr` is CV_8UC3 as OpenCV reads it; `depth` (CV_32FC1 metres) is needed for depth and
  /// rgbd models only. The window of crop_size is centred on the image.
  Detection detect(const cv::Mat& bgr, const cv::Mat& depth = {}) const;
  /// The window is the square about the centre of `roi` whose side is roi's larger side.
  Detection detect(const cv::Mat& bgr, const cv::Mat& depth, const cv::Rect2d& roi) const;
  /// The window of crop_size about `centre` (clamped to the image, as in training).
  Detection detect_at(const cv::Mat& bgr, const cv::Mat& depth, const cv::Point2d& centre) const;
  /// The network input detect_at feeds the model: [1, C, input_size, input_size].
  Tensor input_at(const cv::Mat& bgr, const cv::Mat& depth, const cv::Point2d& centre) const;

 private:
  void adopt(std::shared_ptr<models::GraspModel> model);
  /// Fills in the sizes left at 0 (300, then the crop side).
  void resolve_sizes();
  Detection run(const cv::Mat& bgr, const cv::Mat& depth, const data::CropTransform& crop) const;
  Tensor prepare(const cv::Mat& bgr, const cv::Mat& depth, const data::CropTransform& crop) const;
  data::CropTransform window_at(const cv::Point2d& centre, const cv::Size& image) const;

  std::shared_ptr<models::GraspModel> model_;
  data::InputKind input_ = data::InputKind::kRgb;
  DetectorOptions options_;
  models::CheckpointInfo info_;
};

/// The detector's prediction for a sample as GGCNN evaluates it: a Cornell sample's window about
/// the centre of its positive rectangles (options().window; the image centre when it has none),
/// a Jacquard sample's whole image resized to the network side (Framing::kWholeImage).
ImagePrediction detect_sample(const GraspDetector& detector, const data::Sample& sample);

/// detect_sample with `detector` as evaluate's predictor (the detector must outlive it).
Predictor detector_predictor(const GraspDetector& detector);

}  // namespace vqgrasp::detect
