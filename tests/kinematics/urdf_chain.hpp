// Test-only, independent evaluation of a URDF joint chain: reads the <joint> elements of the
// URDF XML itself and composes 4x4 homogeneous matrices written out by hand, so the library's
// table and FK are checked against the source rather than against themselves.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace vqgrasp::kinematics::testing {

struct UrdfJoint {
  std::string name, type, parent, child;
  double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0}, axis[3] = {1, 0, 0};
  double lower = 0, upper = 0, velocity = 0;
};

class UrdfChain {
 public:
  explicit UrdfChain(const std::string& urdf_path);
  /// Joints from the root `base` down to `link`, in order.
  std::vector<UrdfJoint> chain_to(const std::string& link) const;
  /// Pose of `link` in base (4x4), with the revolute joints' angles by name (missing = 0).
  Eigen::Matrix4d pose_of(const std::string& link, const std::map<std::string, double>& q) const;

 private:
  std::map<std::string, UrdfJoint> by_child_;
};

/// Path of the shared Baxter URDF, or "" when the shared data folder is absent.
std::string baxter_urdf_path();

}  // namespace vqgrasp::kinematics::testing
