// The square crop and augmentation of a Cornell sample as one affine map from source pixels to
// output pixels, applied alike to the image, the depth and the rectangles (so they cannot drift
// apart): rotation by a multiple of 90 degrees about the grasps' centre, the crop window
// (crop_size, centred on that point, clamped to the image, as GGCNN), then a zoom in [zoom_min,
// zoom_max] (default [0.5, 1]) about the window's centre (0.5 keeps the middle half, magnified
// twice) and an optional resize to output_size. Pixel centres sit at integer coordinates.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/grasp/rectangle.hpp"

namespace vqgrasp::data {

struct CropOptions {
  int crop_size = 300;         ///< side of the square window taken from the source image
  int output_size = 0;         ///< side of the result; 0 means crop_size
  bool random_rotate = false;  ///< a random multiple of 90 degrees
  bool random_zoom = false;    ///< a random zoom in [zoom_min, zoom_max]
  double zoom_min = 0.5;
  double zoom_max = 1.0;
};

class CropTransform {
 public:
  /// Requires crop_size > 0, output_size >= 0, zoom > 0.
  CropTransform(const cv::Point2d& centre, const cv::Size& image_size, const CropOptions& options,
                int quarter_turns = 0, double zoom = 1.0);

  /// Draws the rotation and zoom that `options` asks for from `rng`.
  static CropTransform random(const cv::Point2d& centre, const cv::Size& image_size,
                              const CropOptions& options, Generator& rng);

  /// Source (x, y) -> output (x, y).
  const cv::Matx23d& matrix() const { return matrix_; }
  int output_size() const { return output_size_; }
  /// Counter-clockwise rotation on screen, radians (a multiple of pi/2).
  double rotation() const;
  double zoom() const { return zoom_; }
  /// How lengths change from source to output pixels (grasp openings scale by it).
  double length_scale() const;

  cv::Point2d apply(const cv::Point2d& p) const;
  grasp::GraspRectangle apply(const grasp::GraspRectangle& r) const {
    return r.transformed(matrix_);
  }
  /// The output image; outside the source, pixels mirror its border (GGCNN's 'symmetric').
  cv::Mat warp(const cv::Mat& image, int interpolation = cv::INTER_LINEAR) const;

 private:
  cv::Matx23d matrix_;
  int output_size_;
  int quarter_turns_;
  double zoom_;
  double crop_size_;
};

}  // namespace vqgrasp::data
