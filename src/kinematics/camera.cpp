// Camera intrinsics file I/O and pixel <-> camera-frame conversions.
#include "vqgrasp/kinematics/camera.hpp"

#include <Eigen/LU>
#include <cmath>

#include "file_storage.hpp"
#include "vqgrasp/support/data_paths.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {
constexpr int kMaxImageSide = 1 << 16;
}  // namespace

CameraModel load_camera(const std::string& path) {
  return detail::with_file_errors(path, [&] {
    cv::FileStorage fs = detail::open_for_reading(path);
    const cv::Mat k = detail::required_matrix(fs, path, "camera_matrix", 3, 3);
    CameraModel camera;
    camera.fx = k.at<double>(0, 0);
    camera.fy = k.at<double>(1, 1);
    camera.cx = k.at<double>(0, 2);
    camera.cy = k.at<double>(1, 2);
    if (!(camera.fx > 0.0 && camera.fy > 0.0))
      throw FileError(path, "camera_matrix has a non-positive focal length");
    if (!fs["distortion_coefficients"].empty()) {
      const cv::Mat d = detail::required_matrix(fs, path, "distortion_coefficients", 0, 0);
      camera.distortion.assign(d.begin<double>(), d.end<double>());
      const std::size_t n = camera.distortion.size();
      if (n != 4 && n != 5 && n != 8)
        throw FileError(path, "distortion_coefficients has " + std::to_string(n) +
                                  " values, expected 4, 5 or 8");
    }
    camera.width = detail::required_integer(fs, path, "image_width", 1, kMaxImageSide);
    camera.height = detail::required_integer(fs, path, "image_height", 1, kMaxImageSide);
    return camera;
  });
}

void save_camera(const CameraModel& camera, const std::string& path) {
  cv::FileStorage fs = detail::open_for_writing(path);
  fs << "image_width" << camera.width << "image_height" << camera.height;
  fs << "camera_matrix"
     << (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  if (!camera.distortion.empty())
    fs << "distortion_coefficients" << cv::Mat(camera.distortion, true).reshape(1, 1);
}

std::string default_camera_file() {
  return data_file("cameras/realsense_d435_640x480.yaml").string();
}

namespace {
// OpenCV's rational + tangential model: normalised undistorted (x, y) -> distorted.
Eigen::Vector2d distort(const std::vector<double>& d, const Eigen::Vector2d& p) {
  if (d.empty()) return p;
  auto k = [&d](std::size_t i) { return i < d.size() ? d[i] : 0.0; };
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial =
      (1 + r2 * (k(0) + r2 * (k(1) + r2 * k(4)))) / (1 + r2 * (k(5) + r2 * (k(6) + r2 * k(7))));
  return Eigen::Vector2d(x * radial + 2 * k(2) * x * y + k(3) * (r2 + 2 * x * x),
                         y * radial + k(2) * (r2 + 2 * y * y) + 2 * k(3) * x * y);
}

// Inverse of distort by Newton's method with a numerical Jacobian (converges in a few steps
// for lens distortions of real cameras).
Eigen::Vector2d undistort(const std::vector<double>& d, const Eigen::Vector2d& distorted) {
  Eigen::Vector2d p = distorted;
  if (d.empty()) return p;
  constexpr double kStep = 1e-7;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::Vector2d residual = distort(d, p) - distorted;
    if (residual.norm() < 1e-14) break;
    Eigen::Matrix2d jacobian;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d q = p;
      q(c) += kStep;
      jacobian.col(c) = (distort(d, q) - distort(d, p)) / kStep;
    }
    p -= jacobian.inverse() * residual;
  }
  return p;
}
}  // namespace

Eigen::Vector3d pixel_to_camera(const CameraModel& camera, double u, double v, double depth) {
  if (!(depth > 0.0) || !std::isfinite(depth))
    throw ValueError("depth " + std::to_string(depth) + " m is not a positive distance");
  const Eigen::Vector2d distorted((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
  const Eigen::Vector2d p = undistort(camera.distortion, distorted);
  return Eigen::Vector3d(p.x() * depth, p.y() * depth, depth);
}

Eigen::Vector2d camera_to_pixel(const CameraModel& camera, const Eigen::Vector3d& point) {
  if (!(point.z() > 0.0))
    throw ValueError("point with z = " + std::to_string(point.z()) + " is behind the camera");
  const Eigen::Vector2d p = distort(camera.distortion, point.head<2>() / point.z());
  return Eigen::Vector2d(camera.fx * p.x() + camera.cx, camera.fy * p.y() + camera.cy);
}

}  // namespace vqgrasp::kinematics
