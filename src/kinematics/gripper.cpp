// The closing axis of Baxter's electric gripper in the base frame.
#include "vqgrasp/kinematics/gripper.hpp"

#include <cmath>

#include "vqgrasp/kinematics/orientation.hpp"

namespace vqgrasp::kinematics {

double closing_yaw(const Eigen::Matrix3d& tool_rotation) {
  return fold_grasp_angle(std::atan2(tool_rotation(1, 1), tool_rotation(0, 1)));
}

}  // namespace vqgrasp::kinematics
