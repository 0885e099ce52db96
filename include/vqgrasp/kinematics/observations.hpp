// Calibration observations: the same grasp pose seen by the camera and reached by the robot, as
// 7-vectors, read from and written to CSV with the header
// cx,cy,cz,cqx,cqy,cqz,cqw,rx,ry,rz,rqx,rqy,rqz,rqw.
#pragma once

#include <string>
#include <vector>

#include "vqgrasp/kinematics/pose.hpp"

namespace vqgrasp::kinematics {

struct Observation {
  Vector7d camera;  ///< pose in the camera frame
  Vector7d robot;   ///< the same grasp in the robot's base frame
};

/// Throws FileError naming the file and line of a malformed row (wrong header, field count,
/// non-number, zero quaternion).
std::vector<Observation> read_observations(const std::string& path);
void write_observations(const std::vector<Observation>& observations, const std::string& path);

}  // namespace vqgrasp::kinematics
