// Pixel grasp -> camera 7-vector -> robot grasp pose.
#include "vqgrasp/kinematics/grasp_target.hpp"

namespace vqgrasp::kinematics {

RobotGrasp robot_grasp(const CameraModel& camera, const GraspMapping& mapping,
                       const PixelGrasp& grasp) {
  RobotGrasp out;
  const Eigen::Vector3d point = pixel_to_camera(camera, grasp.u, grasp.v, grasp.depth_m);
  out.camera = to_vector7(Pose{point, grasp_rotation(grasp.angle)});
  out.pose = from_vector7(apply_mapping(mapping, out.camera));
  out.opening_m = grasp.opening_px * grasp.depth_m / camera.fx;
  return out;
}

}  // namespace vqgrasp::kinematics
