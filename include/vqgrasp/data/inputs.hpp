// Network inputs from a cropped sample, normalised as GGCNN does: RGB scaled to [0, 1] minus the
// image's mean over all channels; depth minus its mean, clipped to [-1, 1]. The input kinds are
// rgb (3 channels R, G, B: the paper's), depth (1) and rgbd (4: depth first, then R, G, B, as
// GGCNN).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace vqgrasp::data {

enum class InputKind { kRgb, kDepth, kRgbd };

int input_channels(InputKind kind);
bool needs_depth(InputKind kind);
bool needs_rgb(InputKind kind);
/// "rgb", "depth" or "rgbd"; ValueError naming the accepted names otherwise.
InputKind parse_input_kind(const std::string& name);
std::string to_string(InputKind kind);

/// CV_8UC3 in OpenCV's B, G, R order -> CV_32FC3 in R, G, B order, normalised.
cv::Mat normalise_rgb(const cv::Mat& bgr);
/// CV_32FC1 metres -> CV_32FC1 normalised.
cv::Mat normalise_depth(const cv::Mat& depth);

/// Copies a CV_32FC1 image row by row to `out` (rows * cols floats); returns the end.
float* copy_plane(const cv::Mat& plane, float* out);

/// Writes the channels of `kind` as planes (C x H x W, row-major) to `out`, which holds
/// input_channels(kind) * H * W floats. Unused images may be empty.
void write_planes(InputKind kind, const cv::Mat& rgb, const cv::Mat& depth, float* out);

}  // namespace vqgrasp::data
