// The detector: crop, normalise, run the network, post-process, detect.
#include "vqgrasp/detect/detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/tensor.hpp"
#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/grasp/grasp_report.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {
namespace {

data::InputKind input_kind_of(std::int64_t channels) {
  switch (channels) {
    case 1:
      return data::InputKind::kDepth;
    case 3:
      return data::InputKind::kRgb;
    case 4:
      return data::InputKind::kRgbd;
    default:
      throw ValueError("GraspDetector: a model with " + std::to_string(channels) +
                       " input channels takes none of rgb (3), depth (1) or rgbd (4)");
  }
}

std::shared_ptr<models::GraspModel> grasp_model(const std::filesystem::path& path,
                                                models::CheckpointInfo& info) {
  std::shared_ptr<models::Model> model = models::load_model(path, &info);
  auto grasp = std::dynamic_pointer_cast<models::GraspModel>(model);
  if (!grasp)
    throw ValueError(path.string() + ": a '" + model->name() +
                     "' model predicts no grasp maps (expected " +
                     models::join_names(models::model_names(true), " or ") + ")");
  return grasp;
}

// A [1, 1, H, W] tensor as a CV_32FC1 image (copied).
cv::Mat to_mat(const Tensor& t) {
  const Shape& s = t.shape();
  if (s.size() != 4 || s[0] != 1 || s[1] != 1)
    throw ShapeError("GraspDetector: expected a [1, 1, H, W] map, got " + shape_string(s));
  return cv::Mat(static_cast<int>(s[2]), static_cast<int>(s[3]), CV_32FC1,
                 const_cast<float*>(t.data()))
      .clone();
}

std::string format_value(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

GraspDetector::GraspDetector(const std::filesystem::path& checkpoint,
                             const DetectorOptions& options)
    : options_(options) {
  adopt(grasp_model(checkpoint, info_));
  const data::StoredPreprocessing stored =
      data::read_preprocessing(info_.extra, checkpoint.string());
  const auto take = [&](const char* key, const auto& trained, auto& value) {
    if (!trained) return;
    if (value != 0 && value != *trained)
      throw TrainingMismatch(checkpoint.string() + ": the model was trained with " + key + " " +
                             info_.extra.at(key) + ", not " + format_value(value));
    value = *trained;
  };
  take("crop_size", stored.crop_size, options_.crop_size);
  take("input_size", stored.input_size, options_.input_size);
  take("width_scale", stored.width_scale, options_.post_process.width_scale);
  if (options_.width_calibration == 0 && stored.width_calibration)
    options_.width_calibration = *stored.width_calibration;
  if (stored.input && *stored.input != input_)
    throw FileError(checkpoint.string(), "metadata input '" + data::to_string(*stored.input) +
                                             "' does not fit the model's " +
                                             std::to_string(model_->input_channels()) +
                                             " input channels");
  if (stored.normalisation && *stored.normalisation != data::kNormalisation)
    throw FileError(checkpoint.string(), "the inputs were normalised as '" + *stored.normalisation +
                                             "'; this vqgrasp knows only '" + data::kNormalisation +
                                             "'");
  resolve_sizes();
}

GraspDetector::GraspDetector(std::shared_ptr<models::GraspModel> model,
                             const DetectorOptions& options)
    : options_(options) {
  adopt(std::move(model));
  resolve_sizes();
}

void GraspDetector::resolve_sizes() {
  if (options_.crop_size <= 0) options_.crop_size = 300;
  if (options_.input_size <= 0) options_.input_size = options_.crop_size;
  if (options_.post_process.width_scale <= 0)
    options_.post_process.width_scale = grasp::kDefaultWidthScale;
  if (!(options_.width_calibration > 0)) {
    if (options_.width_calibration != 0 || std::isnan(options_.width_calibration))
      throw ValueError(
          "GraspDetector: the width calibration must be positive (0: the "
          "checkpoint's), not " +
          format_value(options_.width_calibration));
    options_.width_calibration = 1;
  }
}

void GraspDetector::adopt(std::shared_ptr<models::GraspModel> model) {
  if (!model) throw ValueError("GraspDetector: no model");
  input_ = input_kind_of(model->input_channels());
  model_ = std::move(model);
  model_->eval();
}

Detection GraspDetector::detect(const cv::Mat& bgr, const cv::Mat& depth) const {
  return detect_at(bgr, depth, {(bgr.cols - 1) / 2.0, (bgr.rows - 1) / 2.0});
}

Detection GraspDetector::detect(const cv::Mat& bgr, const cv::Mat& depth,
                                const cv::Rect2d& roi) const {
  if (roi.width <= 0 || roi.height <= 0)
    throw ValueError("GraspDetector: the region of interest is empty");
  data::CropOptions crop;
  crop.crop_size = static_cast<int>(std::lround(std::max(roi.width, roi.height)));
  crop.output_size = options_.input_size;
  const cv::Point2d centre(roi.x + (roi.width - 1) / 2, roi.y + (roi.height - 1) / 2);
  return run(bgr, depth, data::CropTransform(centre, bgr.size(), crop));
}

data::CropTransform GraspDetector::window_at(const cv::Point2d& centre,
                                             const cv::Size& image) const {
  data::CropOptions crop;
  crop.crop_size = options_.crop_size;
  crop.output_size = options_.input_size;
  return data::CropTransform(centre, image, crop);
}

Detection GraspDetector::detect_at(const cv::Mat& bgr, const cv::Mat& depth,
                                   const cv::Point2d& centre) const {
  return run(bgr, depth, window_at(centre, bgr.size()));
}

Tensor GraspDetector::input_at(const cv::Mat& bgr, const cv::Mat& depth,
                               const cv::Point2d& centre) const {
  return prepare(bgr, depth, window_at(centre, bgr.size()));
}

Tensor GraspDetector::prepare(const cv::Mat& bgr, const cv::Mat& depth,
                              const data::CropTransform& crop) const {
  if (bgr.type() != CV_8UC3) throw ValueError("GraspDetector: the image must be CV_8UC3 (BGR)");
  if (data::needs_depth(input_) && depth.empty())
    throw ValueError("GraspDetector: a " + data::to_string(input_) + " model needs a depth image");
  const int size = crop.output_size();
  cv::Mat rgb, d;
  if (data::needs_rgb(input_)) rgb = data::normalise_rgb(crop.warp(bgr));
  if (data::needs_depth(input_)) d = data::normalise_depth(crop.warp(depth));
  Tensor x = Tensor::empty({1, data::input_channels(input_), size, size});
  data::write_planes(input_, rgb, d, x.data());
  return x;
}

Detection GraspDetector::run(const cv::Mat& bgr, const cv::Mat& depth,
                             const data::CropTransform& crop) const {
  const Tensor x = prepare(bgr, depth, crop);
  autograd::NoGradGuard no_grad;
  const grasp::NetworkMaps<Tensor> out = model_->forward(x);
  grasp::PostProcessOptions post_process = options_.post_process;
  post_process.width_scale *= options_.width_calibration;
  Detection detection;
  detection.maps = grasp::post_process(
      {to_mat(out.quality), to_mat(out.cos2), to_mat(out.sin2), to_mat(out.width)}, post_process);
  detection.image_to_maps = crop.matrix();
  detection.grasps = grasp::detect_grasps(detection.maps, options_.peaks, crop.matrix());
  return detection;
}

Predictor detector_predictor(const GraspDetector& detector) {
  return [&detector](const data::Sample& sample) {
    return std::optional<ImagePrediction>(detect_sample(detector, sample));
  };
}

ImagePrediction detect_sample(const GraspDetector& detector, const data::Sample& sample) {
  const cv::Mat image = data::load_image(sample);
  const cv::Mat depth = data::needs_depth(detector.input()) ? data::load_depth(sample) : cv::Mat();
  const Detection d =
      sample.framing == data::Framing::kWholeImage
          ? detector.detect(image, depth, cv::Rect2d(0, 0, image.cols, image.rows))
      : sample.positives.empty() ? detector.detect(image, depth)
      : detector.options().window == WindowPlacement::kRoundedCorners
          ? detector.detect_at(image, depth, grasp::rounded_corner_centre(sample.positives))
          : detector.detect_at(image, depth, grasp::mean_centre(sample.positives));
  return {grasp::rectangles_of(d.grasps), d.maps};
}

}  // namespace vqgrasp::detect
