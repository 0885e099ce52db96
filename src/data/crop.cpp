// Composition of the crop / rotate / zoom / resize affine map and its application.
#include "vqgrasp/data/crop.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "vqgrasp/grasp/affine.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {

// Left (or top) edge of a window of `crop` pixels centred on `centre`, kept inside `extent`.
int window_start(double centre, int crop, int extent) {
  const int start = static_cast<int>(std::lround(centre - crop / 2.0));
  return std::max(0, std::min(start, extent - crop));
}
}  // namespace

CropTransform::CropTransform(const cv::Point2d& centre, const cv::Size& image_size,
                             const CropOptions& options, int quarter_turns, double zoom)
    : output_size_(options.output_size == 0 ? options.crop_size : options.output_size),
      quarter_turns_(((quarter_turns % 4) + 4) % 4),
      zoom_(zoom),
      crop_size_(options.crop_size) {
  if (options.crop_size <= 0 || options.output_size < 0 || !(zoom > 0))
    throw ValueError("CropTransform: crop_size " + std::to_string(options.crop_size) +
                     ", output_size " + std::to_string(options.output_size) + " and zoom " +
                     std::to_string(zoom) + " must be positive");
  // Rotate about the centre rounded to a pixel, so quarter turns map pixels onto pixels.
  const cv::Matx23d rotate =
      grasp::rotation_about(rotation(), {std::round(centre.x), std::round(centre.y)});
  const int left = window_start(centre.x, options.crop_size, image_size.width);
  const int top = window_start(centre.y, options.crop_size, image_size.height);
  const cv::Matx23d crop(1, 0, -left, 0, 1, -top);
  const double mid = (crop_size_ - 1) / 2;
  const cv::Matx23d magnify(1 / zoom, 0, mid - mid / zoom, 0, 1 / zoom, mid - mid / zoom);
  const double r = output_size_ / crop_size_;  // pixel centres: (p + 0.5) r - 0.5
  const cv::Matx23d resize(r, 0, 0.5 * r - 0.5, 0, r, 0.5 * r - 0.5);
  matrix_ = grasp::compose(resize, grasp::compose(magnify, grasp::compose(crop, rotate)));
}

CropTransform CropTransform::random(const cv::Point2d& centre, const cv::Size& image_size,
                                    const CropOptions& options, Generator& rng) {
  if (options.random_zoom && !(options.zoom_min > 0 && options.zoom_min <= options.zoom_max))
    throw ValueError("CropTransform: zoom range [" + std::to_string(options.zoom_min) + ", " +
                     std::to_string(options.zoom_max) + "] must be positive and ordered");
  const int turns = options.random_rotate ? static_cast<int>(rng.uniform_int(4)) : 0;
  const double zoom =
      options.random_zoom
          ? options.zoom_min + (options.zoom_max - options.zoom_min) * rng.uniform_double()
          : 1.0;
  return CropTransform(centre, image_size, options, turns, zoom);
}

double CropTransform::rotation() const {
  return quarter_turns_ * kPi / 2;
}

double CropTransform::length_scale() const {
  return output_size_ / crop_size_ / zoom_;
}

cv::Point2d CropTransform::apply(const cv::Point2d& p) const {
  return grasp::apply_affine(matrix_, p);
}

cv::Mat CropTransform::warp(const cv::Mat& image, int interpolation) const {
  cv::Mat out;
  cv::warpAffine(image, out, cv::Mat(matrix_), cv::Size(output_size_, output_size_), interpolation,
                 cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace vqgrasp::data
