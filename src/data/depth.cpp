// Depth from TIFF or point cloud, and hole filling.
#include "vqgrasp/data/depth.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/photo.hpp>
#include <string>

#include "text_lines.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {

cv::Mat read_depth_tiff(const std::filesystem::path& path) {
  cv::Mat depth = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (depth.empty()) throw FileError(path.string(), "cannot read depth image");
  if (depth.type() != CV_32FC1)
    throw FileError(path.string(), "expected a single-channel float32 depth image");
  return depth;
}

cv::Mat read_point_cloud_depth(const std::filesystem::path& path, const cv::Size& size) {
  const std::string text = detail::read_text_file(path);
  cv::Mat depth = cv::Mat::zeros(size, CV_32FC1);
  const std::vector<std::string_view> lines = detail::split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string_view> tokens = detail::split_tokens(lines[i]);
    double v[5];
    if (tokens.size() != 5) continue;
    bool numeric = true;
    for (std::size_t k = 0; k < 5 && numeric; ++k) numeric = detail::parse_number(tokens[k], v[k]);
    if (!numeric) continue;  // a header line such as "VERSION .7" has other token counts
    const double index = v[4];
    if (!(index >= 0) || index >= static_cast<double>(size.area()) || index != std::floor(index))
      throw FileError(path.string(),
                      "point index " + std::string(tokens[4]) + " is outside the " +
                          std::to_string(size.width) + "x" + std::to_string(size.height) + " image",
                      static_cast<long>(i) + 1);
    const auto pixel = static_cast<int>(index);
    depth.at<float>(pixel / size.width, pixel % size.width) =
        static_cast<float>(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / 1000.0);
  }
  return depth;
}

namespace {
bool is_hole(float d) {
  return !(d > 0.0f) || !std::isfinite(d);  // 0, negative (Jacquard's -1), NaN, infinity
}
}  // namespace

cv::Mat inpaint_depth(const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32FC1);
  float scale = 0.0f;
  bool holes = false;
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) {
      if (is_hole(d[x]))
        holes = true;
      else
        scale = std::max(scale, std::abs(d[x]));
    }
  }
  if (!holes || scale == 0.0f) return depth.clone();
  // OpenCV's inpainting leaves holes next to the image border unfilled (a NaN corner pixel stays
  // 0 with a one-pixel margin), so work on a copy with a two-pixel reflected margin.
  constexpr int kMargin = 2;
  cv::Mat padded;
  cv::copyMakeBorder(depth, padded, kMargin, kMargin, kMargin, kMargin, cv::BORDER_DEFAULT);
  cv::Mat mask = cv::Mat::zeros(padded.size(), CV_8UC1);
  for (int y = 0; y < padded.rows; ++y) {
    float* d = padded.ptr<float>(y);
    unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < padded.cols; ++x)
      if (is_hole(d[x])) {
        m[x] = 1;
        d[x] = 0.0f;
      }
  }
  padded /= scale;  // inpainting expects values within [-1, 1]
  cv::Mat filled;
  cv::inpaint(padded, mask, filled, 1, cv::INPAINT_NS);
  return filled(cv::Rect(kMargin, kMargin, depth.cols, depth.rows)) * scale;
}

}  // namespace vqgrasp::data
