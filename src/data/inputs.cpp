// Normalisation of cropped images and their layout as network input planes.
#include "vqgrasp/data/inputs.hpp"

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
float* copy_plane(const cv::Mat& plane, float* out) {
  CV_Assert(plane.type() == CV_32FC1);
  for (int y = 0; y < plane.rows; ++y, out += plane.cols)
    std::memcpy(out, plane.ptr<float>(y), sizeof(float) * static_cast<std::size_t>(plane.cols));
  return out;
}

int input_channels(InputKind kind) {
  return (needs_depth(kind) ? 1 : 0) + (needs_rgb(kind) ? 3 : 0);
}

bool needs_depth(InputKind kind) {
  return kind != InputKind::kRgb;
}

bool needs_rgb(InputKind kind) {
  return kind != InputKind::kDepth;
}

InputKind parse_input_kind(const std::string& name) {
  if (name == "rgb") return InputKind::kRgb;
  if (name == "depth") return InputKind::kDepth;
  if (name == "rgbd") return InputKind::kRgbd;
  throw ValueError("unknown input kind \"" + name + "\" (expected rgb, depth or rgbd)");
}

std::string to_string(InputKind kind) {
  return kind == InputKind::kRgb ? "rgb" : kind == InputKind::kDepth ? "depth" : "rgbd";
}

cv::Mat normalise_rgb(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(rgb, CV_32FC3, 1.0 / 255.0);
  const cv::Scalar mean = cv::mean(rgb);
  rgb -= cv::Scalar::all((mean[0] + mean[1] + mean[2]) / 3.0);
  return rgb;
}

cv::Mat normalise_depth(const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat out = depth - cv::mean(depth)[0];
  cv::min(out, 1.0, out);
  cv::max(out, -1.0, out);
  return out;
}

void write_planes(InputKind kind, const cv::Mat& rgb, const cv::Mat& depth, float* out) {
  if (needs_depth(kind)) out = copy_plane(depth, out);
  if (needs_rgb(kind)) {
    std::vector<cv::Mat> channels;
    cv::split(rgb, channels);
    for (const cv::Mat& c : channels) out = copy_plane(c, out);
  }
}

}  // namespace vqgrasp::data
