// Forward kinematics and the geometric Jacobian of one Baxter arm (7 revolute joints s0, s1, e0,
// e1, w0, w1, w2), built from the committed table data/robots/baxter_arms.csv that transcribes
// the URDF's chain. Poses are in the URDF root frame `base`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vqgrasp/kinematics/pose.hpp"

namespace vqgrasp::kinematics {

enum class Arm { kLeft, kRight };

/// "left" or "right".
const char* arm_name(Arm arm);
/// Throws ValueError for anything but "left" or "right".
Arm parse_arm(const std::string& name);

/// s0, s1, e0, e1, w0, w1, w2 in radians (56 bytes: no alignment requirements).
using JointVector = Eigen::Matrix<double, 7, 1>;
/// Rows vx, vy, vz, wx, wy, wz (base frame) per joint.
using ArmJacobian = Eigen::Matrix<double, 6, 7>;

/// The shipped chain table.
std::string default_arm_table();

class ArmModel {
 public:
  /// Reads the rows of `arm` from the table (FileError naming the file and line of a bad row, or
  /// a chain that does not run base -> ... -> <arm>_hand through 7 revolute joints).
  static ArmModel load(Arm arm, const std::string& table_path = default_arm_table());

  Arm arm() const { return arm_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }
  const JointVector& max_velocity() const { return velocity_; }
  /// baxter_interface's move_to_neutral: s1 -0.55, e1 0.75, w1 1.26, the rest 0.
  JointVector neutral() const;
  /// Every link of the chain and every tool frame (e.g. left_hand, left_gripper, left_fingertip).
  std::vector<std::string> frame_names() const;
  /// <arm>_gripper.
  std::string default_frame() const;

  bool within_limits(const JointVector& q, double tolerance = 1e-9) const;
  JointVector clamp(const JointVector& q) const;

  /// Pose of `frame` in `base`; ValueError naming the frame and the known ones if unknown.
  Pose forward(const JointVector& q, const std::string& frame) const;
  /// d(frame velocity)/d(joint rates) at q, for the frame's origin.
  ArmJacobian jacobian(const JointVector& q, const std::string& frame) const;

  /// A ball every position of a frame lies in, whatever the joints: centred on the first joint's
  /// axis point (s0, fixed in base), its radius the sum of the link offsets after it.
  struct Reach {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };
  Reach reach(const std::string& frame) const;

 private:
  struct Link {
    std::string child;
    Pose origin;           ///< parent -> joint frame at q = 0
    Eigen::Vector3d axis;  ///< in the joint frame; zero for a fixed link
  };
  struct Frame {
    std::string name;
    std::size_t after_link;  ///< the frame hangs off chain_[after_link]'s child
    Pose offset;
  };
  const Frame& frame(const std::string& name) const;
  /// The link poses (child frames) along the chain up to and including `last`.
  std::vector<Pose> link_poses(const JointVector& q, std::size_t last) const;

  Arm arm_ = Arm::kLeft;
  std::vector<Link> chain_;
  std::vector<Frame> frames_;
  std::vector<std::string> joint_names_;
  JointVector lower_, upper_, velocity_;
};

}  // namespace vqgrasp::kinematics
