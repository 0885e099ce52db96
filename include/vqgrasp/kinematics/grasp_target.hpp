// From a grasp detected in the image (pixel centre, angle, opening, depth at the centre) to the
// gripper pose in the robot's base frame: back-projection by the camera model, the paper's
// (pi, 0, theta) camera orientation, then a camera-to-robot mapping.
#pragma once

#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"

namespace vqgrasp::kinematics {

struct PixelGrasp {
  double u = 0.0, v = 0.0;  ///< grasp centre, pixels of the camera image (x = column)
  double angle = 0.0;       ///< radians, counter-clockwise on screen (GGCNN's convention)
  double opening_px = 0.0;  ///< gripper opening in pixels
  double depth_m = 0.0;     ///< depth at the grasp centre
};

struct RobotGrasp {
  Pose pose;               ///< grasp centre, top-down orientation, base frame
  double opening_m = 0.0;  ///< opening_px at depth_m, in metres
  Vector7d camera;         ///< the camera-side 7-vector that was mapped
};

RobotGrasp robot_grasp(const CameraModel& camera, const GraspMapping& mapping,
                       const PixelGrasp& grasp);

}  // namespace vqgrasp::kinematics
