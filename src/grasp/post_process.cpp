// GGCNN's post-processing of network outputs and scipy's Gaussian filter.
#include "vqgrasp/grasp/post_process.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::grasp {
namespace {

std::string describe(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols) + " (type " +
         std::to_string(m.type()) + ")";
}

}  // namespace

cv::Mat gaussian_filter(const cv::Mat& image, double sigma, double truncate) {
  cv::Mat source;
  image.convertTo(source, CV_64F);
  cv::Mat out;
  if (sigma <= 0) {
    source.convertTo(out, CV_32F);
    return out;
  }
  const int radius = static_cast<int>(truncate * sigma + 0.5);
  cv::Mat kernel(2 * radius + 1, 1, CV_64F);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    const double w = std::exp(-0.5 * i * i / (sigma * sigma));
    kernel.at<double>(i + radius) = w;
    sum += w;
  }
  kernel /= sum;
  cv::Mat filtered;
  cv::sepFilter2D(source, filtered, CV_64F, kernel, kernel, cv::Point(-1, -1), 0.0,
                  cv::BORDER_REPLICATE);
  filtered.convertTo(out, CV_32F);
  return out;
}

DetectionMaps post_process(const NetworkMaps<cv::Mat>& output, const PostProcessOptions& options) {
  const cv::Mat* maps[] = {&output.quality, &output.cos2, &output.sin2, &output.width};
  for (const cv::Mat* m : maps)
    if (m->type() != CV_32FC1 || m->size() != output.quality.size() || m->empty())
      throw ShapeError("post_process: the four maps must be CV_32FC1 of one size; got Q " +
                       describe(output.quality) + ", cos " + describe(output.cos2) + ", sin " +
                       describe(output.sin2) + ", width " + describe(output.width));
  cv::Mat angle(output.quality.size(), CV_32FC1);
  for (int y = 0; y < angle.rows; ++y)
    for (int x = 0; x < angle.cols; ++x)
      angle.at<float>(y, x) = static_cast<float>(
          std::atan2(output.sin2.at<float>(y, x), output.cos2.at<float>(y, x)) / 2.0);
  cv::Mat width;
  output.width.convertTo(width, CV_32F, options.width_scale);
  return {gaussian_filter(output.quality, options.quality_sigma),
          gaussian_filter(angle, options.angle_sigma), gaussian_filter(width, options.width_sigma)};
}

}  // namespace vqgrasp::grasp
