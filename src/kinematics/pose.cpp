// Conversions between Pose and the paper's 7-vector form.
#include "vqgrasp/kinematics/pose.hpp"

namespace vqgrasp::kinematics {

Pose make_pose(const Eigen::Vector3d& position, const Quaternion& q) {
  return Pose{position, quaternion_to_rotation(q)};
}

Vector7d to_vector7(const Pose& pose) {
  const Quaternion q = pose.quaternion();
  Vector7d v;
  v << pose.position, q.x, q.y, q.z, q.w;
  return v;
}

Pose from_vector7(const Vector7d& v) {
  return make_pose(v.head<3>(), Quaternion{v(3), v(4), v(5), v(6)});
}

}  // namespace vqgrasp::kinematics
