// Generation of synthetic camera/robot observation pairs from a known scene.
#include "vqgrasp/kinematics/synthetic_observations.hpp"

#include <cmath>
#include <random>
#include <string>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {

SyntheticScene::SyntheticScene() {
  Eigen::Matrix3d down;  // columns: camera x, y, z in the robot frame
  down << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  camera_rotation = down * Eigen::AngleAxisd(deg_to_rad(3.0), Eigen::Vector3d::UnitX());
}

double SyntheticScene::yaw_offset() const {
  // The camera's grasp angle is counter-clockwise on screen, i.e. about the camera's -z, which
  // points up (the robot's +z): angle 0 (image x) lands on the robot yaw of camera x.
  return std::atan2(camera_rotation(1, 0), camera_rotation(0, 0));
}

std::vector<Observation> synthesize_observations(const SyntheticScene& scene, int positions,
                                                 std::uint64_t seed) {
  if (positions < 1) throw ValueError("synthesize_observations: positions must be >= 1");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Observation> out;
  for (int p = 0; p < positions; ++p) {
    const Eigen::Vector3d robot_position(scene.x_min + (scene.x_max - scene.x_min) * unit(rng),
                                         scene.y_min + (scene.y_max - scene.y_min) * unit(rng),
                                         scene.table_z + scene.max_object_height * unit(rng));
    const Eigen::Vector3d camera_position =
        scene.camera_rotation.transpose() * (robot_position - scene.camera_position);
    for (double angle : scene.angles) {
      const double camera_angle = fold_grasp_angle(angle);
      Observation o;
      o.robot = to_vector7(
          Pose{robot_position, rpy_to_rotation(Rpy{kPi, 0.0, camera_angle + scene.yaw_offset()})});
      const Eigen::Vector3d noise(gauss(rng), gauss(rng), gauss(rng));
      o.camera =
          to_vector7(Pose{camera_position + scene.position_noise_m * noise,
                          grasp_rotation(camera_angle + scene.angle_noise_rad * gauss(rng))});
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace vqgrasp::kinematics
