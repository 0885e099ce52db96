// Umeyama/Kabsch fit of camera-to-robot positions plus the grasp-angle offset.
#include "vqgrasp/kinematics/rigid_mapping.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {

Vector7d RigidMapping::apply(const Vector7d& camera) const {
  const Pose c = from_vector7(camera);
  return to_vector7(Pose{rotation * c.position + translation,
                         grasp_rotation(grasp_angle_of(c.rotation) + yaw_offset)});
}

RigidMapping fit_rigid_mapping(const std::vector<Observation>& observations) {
  const Eigen::Index n = static_cast<Eigen::Index>(observations.size());
  if (n < 3)
    throw ValueError("the rigid fit needs at least 3 observations, got " + std::to_string(n));
  Eigen::Matrix3Xd source(3, n), target(3, n);
  double sin_sum = 0.0, cos_sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Pose c = from_vector7(observations[i].camera);
    const Pose r = from_vector7(observations[i].robot);
    source.col(i) = c.position;
    target.col(i) = r.position;
    // Mean of the doubled angle difference: a difference of pi counts as none.
    const double difference = grasp_angle_of(r.rotation) - grasp_angle_of(c.rotation);
    sin_sum += std::sin(2.0 * difference);
    cos_sum += std::cos(2.0 * difference);
  }
  const Eigen::Matrix3Xd centred = source.colwise() - source.rowwise().mean();
  const Eigen::Vector3d spread = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  if (spread(1) <= 1e-9 * std::max(spread(0), 1e-12))
    throw ValueError("the rigid fit needs camera positions that are not all on one line");
  const Eigen::Matrix4d transform = Eigen::umeyama(source, target, false);
  RigidMapping m;
  m.rotation = transform.topLeftCorner<3, 3>();
  m.translation = transform.topRightCorner<3, 1>();
  m.yaw_offset = fold_grasp_angle(0.5 * std::atan2(sin_sum, cos_sum));
  return m;
}

}  // namespace vqgrasp::kinematics
