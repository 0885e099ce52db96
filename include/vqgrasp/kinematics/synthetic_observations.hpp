// Synthetic calibration observations in the paper's layout (positions x grasp angles, poses of
// the (pi, 0, theta) form) from a known camera-to-robot transform plus Gaussian noise on what the
// camera sees, for testing and documenting the mappings without a robot.
#pragma once

#include <cstdint>
#include <vector>

#include "vqgrasp/kinematics/observations.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {

struct SyntheticScene {
  /// Robot <- camera: a camera 0.8 m above the table looking down (its z axis along the robot's
  /// -z), image x along the robot's -y, tilted 3 degrees about its x axis.
  Eigen::Matrix3d camera_rotation;
  Eigen::Vector3d camera_position{0.70, 0.20, 0.60};
  double table_z = -0.20;             ///< robot frame
  double x_min = 0.55, x_max = 0.85;  ///< region of grasp centres on the table
  double y_min = 0.05, y_max = 0.35;
  double max_object_height = 0.10;  ///< grasp centres lie 0 .. this above the table
  /// Camera grasp angles; kept clear of +-pi/2, where the folded (pi, 0, theta) quaternion jumps.
  std::vector<double> angles{-kPi / 3, -kPi / 9, kPi / 9, kPi / 3};
  double position_noise_m = 0.002;  ///< std. dev. per camera coordinate
  double angle_noise_rad = 0.01;    ///< std. dev. of the camera grasp angle

  SyntheticScene();
  /// Robot grasp angle minus camera grasp angle for a camera looking straight down.
  double yaw_offset() const;
};

/// positions x scene.angles observations (the paper: 10 x 4), deterministic for a seed. The robot
/// side is exact; the camera side carries the noise. The robot angle continues the camera angle
/// (theta_camera + yaw_offset, not folded) as a robot taught by hand would record it.
std::vector<Observation> synthesize_observations(const SyntheticScene& scene, int positions,
                                                 std::uint64_t seed);

}  // namespace vqgrasp::kinematics
