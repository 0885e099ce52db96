// Depth images of a Cornell sample, CV_32FC1 in metres: from pcdNNNNd.tiff (float32), or from the
// pcdNNNN.txt point cloud (PCD text, x y z in millimetres, the index field gives the pixel, depth =
// range), with holes (0, negative as Jacquard's stereo -1, NaN, infinity) filled by OpenCV's
// Navier-Stokes inpainting as GGCNN does.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace vqgrasp::data {

/// A single-channel float32 TIFF; FileError when unreadable or of another type.
cv::Mat read_depth_tiff(const std::filesystem::path& path);

/// Depth from a PCD text point cloud into an image of `size` (pixels without a point are 0).
/// Lines that are not five numbers (the header) are skipped; an index outside the image is a
/// FileError naming the file and line.
cv::Mat read_point_cloud_depth(const std::filesystem::path& path, const cv::Size& size);

/// A copy of `depth` with every pixel that is not a positive finite depth (0, Jacquard's -1, NaN,
/// infinity) filled from its neighbours.
cv::Mat inpaint_depth(const cv::Mat& depth);

}  // namespace vqgrasp::data
