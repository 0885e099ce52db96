// 2-D affine maps on image coordinates (x = column, y = row, y pointing down), shared by grasp
// rectangles and the image crops that must move with them.
#pragma once

#include <opencv2/core.hpp>

namespace vqgrasp::grasp {

/// A (x, y, 1).
cv::Point2d apply_affine(const cv::Matx23d& a, const cv::Point2d& p);

/// Rotation by `angle` radians counter-clockwise on screen about `pivot`; cos and sin within
/// 1e-12 of -1, 0 or 1 are snapped, so quarter turns map pixel centres exactly onto pixel centres.
cv::Matx23d rotation_about(double angle, const cv::Point2d& pivot);

/// a after b: x -> a (b x).
cv::Matx23d compose(const cv::Matx23d& a, const cv::Matx23d& b);

}  // namespace vqgrasp::grasp
