// Scoring a detector over a Cornell dataset with the rectangle metric: the one loop both
// evaluate_iou paths share (a folder of prediction files, a checkpoint), its per-image results
// and their JSON and CSV forms.
#pragma once

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/detect/prediction_files.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/grasp/post_process.hpp"

namespace vqgrasp::detect {

/// What a detector says about one image: rectangles in the image's coordinates, best first,
/// and, for a network, the maps they were read from (empty otherwise).
struct ImagePrediction {
  std::vector<grasp::GraspRectangle> grasps;
  grasp::DetectionMaps maps;
};

struct ImageResult {
  std::string id;         ///< the sample's name: "pcd0100", "0_1a9fa4c2..."
  std::string folder;     ///< the dataset subfolder ("01"), or ""
  bool missing = false;   ///< no prediction for this image (scored as a failure)
  bool detected = false;  ///< the prediction holds at least one grasp
  /// The peak of the post-processed Q map (NaN without maps, as for prediction files): an image
  /// on which no grasp was detected had no Q peak at the detection threshold.
  double quality_peak = std::nan("");
  /// The top-1 rectangle's opening over that of the true rectangle whose centre is nearest its
  /// centre (NaN without a detection or a true rectangle): above 1, the detection is too wide.
  double opening_ratio = std::nan("");
  grasp::ImageScore score;
};

/// The quartiles of the images' opening ratios (NaN when no image has one).
struct OpeningRatios {
  std::size_t images = 0;
  double q1 = std::nan(""), median = std::nan(""), q3 = std::nan("");
};

/// How the images' Q peaks spread (images with maps only; all NaN when there are none).
struct QualityPeaks {
  std::size_t images = 0;
  double min = std::nan(""), median = std::nan(""), max = std::nan("");
};

struct Evaluation {
  std::vector<ImageResult> images;
  grasp::AccuracySummary summary;
  std::vector<std::string> missing;  ///< ids of the images without a prediction
  std::size_t undetected = 0;        ///< images with a prediction that holds no grasp
  QualityPeaks quality_peaks;
  OpeningRatios opening_ratios;
  grasp::MetricOptions options;
};

/// The detector: the prediction for a sample, or nullopt when it has none.
using Predictor = std::function<std::optional<ImagePrediction>(const data::Sample&)>;
/// The predictor of a folder of prediction files: the file's rectangles, nullopt when missing.
Predictor file_predictor(const PredictionFolder& folder);

/// Called after each image is scored (for overlays, say).
using ImageCallback = std::function<void(const data::Sample&, const ImagePrediction*,
                                         const ImageResult&, std::size_t position)>;

/// Scores the samples at `indices` (positions in dataset.samples()) against their positive
/// rectangles, in order, with a progress line on stderr.
Evaluation evaluate(const data::GraspDataset& dataset, const std::vector<std::size_t>& indices,
                    const Predictor& predict, const grasp::MetricOptions& options = {},
                    const ImageCallback& on_image = {});

/// {"accuracy", "ci95": [low, high], "images", "successes", "missing": [ids], "undetected",
///  "quality_peak": {"images", "min", "median", "max"} (null values without maps),
///  "opening_ratio": {"images", "q1", "median", "q3"} (null values when no image has one),
///  "top_n", "iou", "per_image": [{"id", "success", "best_iou", "angle_error_deg" (null when
///  undefined), "missing", "detected", "quality_peak" (null without maps), "opening_ratio" (null
///  without a detection)}]}, compact when indent < 0.
std::string to_json(const Evaluation& evaluation, int indent = -1);

/// "id,folder,success,best_iou,angle_error_deg,missing,detected,quality_peak,opening_ratio" rows
/// (an empty angle, peak or ratio when undefined).
std::string to_csv(const Evaluation& evaluation);

/// "accuracy 85.0% (95% CI 64.0%-94.8%) over 20 images (17 successes)", then how many images
/// had no grasp detected and, with maps, the spread of the Q peaks ("Q peak min 0.12, median
/// 0.41, max 0.77"), the opening ratios' quartiles when any image has one ("opening ratio median
/// 1.27 (quartiles 1.05-1.52)"), and, when some are missing, their ids.
std::string describe(const Evaluation& evaluation);

}  // namespace vqgrasp::detect
