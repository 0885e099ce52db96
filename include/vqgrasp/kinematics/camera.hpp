// Pinhole camera with OpenCV distortion, read from the FileStorage YAML OpenCV's calibration
// sample writes; back-projects pixel + depth to camera XYZ (x right, y down, z forward) and
// projects back. Pixels are always those of the whole camera image: the detector already maps its
// grasps from the network's window back to the image, so there is one crop model only.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace vqgrasp::kinematics {

struct CameraModel {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  /// OpenCV order k1, k2, p1, p2[, k3[, k4, k5, k6]]; empty means none.
  std::vector<double> distortion;
  int width = 0;
  int height = 0;
};

/// Reads camera_matrix, distortion_coefficients, image_width, image_height. Throws FileError
/// naming the file (and the line, for a YAML syntax error) or the missing/invalid key.
CameraModel load_camera(const std::string& path);
void save_camera(const CameraModel& camera, const std::string& path);

/// The RealSense D435 colour stream at 640x480 shipped in data/cameras/.
std::string default_camera_file();

/// Pixel (u, v) of the image (x = column) and depth along the optical axis (metres, > 0) ->
/// camera XYZ, undistorting the pixel. Throws ValueError for a non-positive or non-finite depth.
Eigen::Vector3d pixel_to_camera(const CameraModel& camera, double u, double v, double depth);

/// Camera XYZ (z > 0) -> distorted pixel of the image.
Eigen::Vector2d camera_to_pixel(const CameraModel& camera, const Eigen::Vector3d& point);

}  // namespace vqgrasp::kinematics
