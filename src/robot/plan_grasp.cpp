// The chain from the detector's best grasp to the safe grasp's joint waypoints, with a status
// for every way it can stop short.
#include "vqgrasp/robot/plan_grasp.hpp"

#include <cmath>
#include <cstdio>

#include "vqgrasp/kinematics/plan_error.hpp"
#include "vqgrasp/robot/grasp_depth.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::robot {
namespace {

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

GraspPlanResult stop(GraspPlanResult result, PlanStatus status, const std::string& reason) {
  result.status = status;
  result.reason = reason;
  return result;
}

PlanStatus status_of(kinematics::PlanFailure failure) {
  switch (failure) {
    case kinematics::PlanFailure::kBelowTable:
      return PlanStatus::kBelowTable;
    case kinematics::PlanFailure::kUnreachable:
      return PlanStatus::kUnreachable;
    case kinematics::PlanFailure::kJointLimits:
      return PlanStatus::kJointLimits;
  }
  return PlanStatus::kJointLimits;
}

void require_camera_size(const cv::Mat& image, const kinematics::CameraModel& camera,
                         const char* what) {
  if (image.cols != camera.width || image.rows != camera.height)
    throw ValueError(std::string("plan_grasp: the ") + what + " is " + std::to_string(image.cols) +
                     "x" + std::to_string(image.rows) + " but the camera model is " +
                     std::to_string(camera.width) + "x" + std::to_string(camera.height));
}

kinematics::RobotGrasp mapped(const RobotSetup& setup, const grasp::Grasp& g, double depth) {
  return kinematics::robot_grasp(setup.camera, setup.mapping,
                                 {g.centre.x, g.centre.y, g.angle, g.opening, depth});
}

}  // namespace

RobotSetup load_robot_setup(const std::string& camera_file, const std::string& mapping_file,
                            kinematics::Arm arm) {
  return RobotSetup{kinematics::load_camera(camera_file), kinematics::load_mapping(mapping_file),
                    kinematics::ArmModel::load(arm)};
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPlanned:
      return "planned";
    case PlanStatus::kNoGrasp:
      return "no_grasp";
    case PlanStatus::kDepthMissing:
      return "depth_missing";
    case PlanStatus::kBelowTable:
      return "below_table";
    case PlanStatus::kUnreachable:
      return "unreachable";
    case PlanStatus::kJointLimits:
      return "joint_limits";
  }
  return "unknown";
}

GraspPlanResult plan_grasp(const RobotSetup& setup, const std::vector<grasp::DetectedGrasp>& grasps,
                           const cv::Mat& depth, const GraspPlanOptions& options) {
  GraspPlanResult result;
  if (!depth.empty()) require_camera_size(depth, setup.camera, "depth image");
  if (grasps.empty())
    return stop(result, PlanStatus::kNoGrasp,
                format("no grasp above the quality threshold %.3f", options.min_quality));
  if (!(grasps.front().quality > options.min_quality))
    return stop(result, PlanStatus::kNoGrasp,
                format("the best grasp's quality %.3f does not exceed the threshold %.3f",
                       grasps.front().quality, options.min_quality));
  result.grasp = grasps.front();
  const grasp::Grasp& g = result.grasp->grasp;

  std::optional<double> table_z = options.trajectory.table_z;
  if (!depth.empty()) {
    const std::optional<DepthReading> centre = centre_depth(depth, g);
    if (!centre)
      return stop(result, PlanStatus::kDepthMissing,
                  format("no valid depth in the grasp's middle third at (%.1f, %.1f)", g.centre.x,
                         g.centre.y));
    result.depth_m = centre->depth_m;
    result.depth_pixels = centre->pixels;
    result.target = mapped(setup, g, result.depth_m);
    if (!table_z) {
      const std::optional<DepthReading> jaws = jaw_depth(depth, g);
      if (!jaws)
        return stop(result, PlanStatus::kDepthMissing,
                    format("no valid depth under the jaws of the grasp at (%.1f, %.1f) to find "
                           "the table; give the table's height",
                           g.centre.x, g.centre.y));
      table_z = mapped(setup, g, jaws->depth_m).pose.position.z();
    }
  } else {
    if (!options.table_distance_m || !options.object_height_m)
      return stop(result, PlanStatus::kDepthMissing,
                  "no depth image, and not both a table distance and an object height");
    // The table at the grasp pixel, then the depth along the same ray whose mapped point lies
    // the object's height above it (the mappings are affine in the depth).
    const double d0 = *options.table_distance_m, d1 = d0 - *options.object_height_m;
    if (!(d1 > 0.0))
      return stop(result, PlanStatus::kDepthMissing,
                  format("the object height %.3f m is not less than the table distance %.3f m",
                         *options.object_height_m, d0));
    const double z0 = mapped(setup, g, d0).pose.position.z();
    const double rise = (mapped(setup, g, d1).pose.position.z() - z0) / (d1 - d0);
    if (!table_z) table_z = z0;
    if (!(std::abs(rise) > 1e-9))
      return stop(result, PlanStatus::kDepthMissing,
                  "the camera ray through the grasp is level with the table");
    result.depth_m = d0 + (*table_z + *options.object_height_m - z0) / rise;
    if (!(result.depth_m > 0.0))
      return stop(result, PlanStatus::kDepthMissing,
                  format("the grasp centre would be %.3f m from the camera", result.depth_m));
    result.target = mapped(setup, g, result.depth_m);
  }
  result.table_z = *table_z;
  result.object_height_m = result.target.pose.position.z() - result.table_z;
  if (!(result.object_height_m >= options.min_object_height_m))
    return stop(
        result, PlanStatus::kBelowTable,
        format("the grasp centre at z = %.4f m is not %.3f m above the table at z = "
               "%.4f m: nothing between the jaws to grasp",
               result.target.pose.position.z(), options.min_object_height_m, result.table_z));

  kinematics::PlanOptions trajectory = options.trajectory;
  trajectory.table_z = result.table_z;
  if (trajectory.frame.empty())
    trajectory.frame = std::string(kinematics::arm_name(setup.arm.arm())) + "_fingertip";
  try {
    result.plan =
        kinematics::plan_grasp(setup.arm, result.target.pose, result.object_height_m, trajectory);
  } catch (const kinematics::PlanError& e) {
    return stop(result, status_of(e.failure()), e.what());
  }
  result.status = PlanStatus::kPlanned;
  return result;
}

ImagePlan plan_grasp(const RobotSetup& setup, const detect::GraspDetector& detector,
                     const cv::Mat& bgr, const cv::Mat& depth,
                     const detect::DetectionWindow& window, const GraspPlanOptions& options) {
  require_camera_size(bgr, setup.camera, "image");
  ImagePlan out;
  out.detection = detect::detect_in_window(detector, bgr, depth, window);
  out.result = plan_grasp(setup, out.detection.grasps, depth, options);
  return out;
}

}  // namespace vqgrasp::robot
