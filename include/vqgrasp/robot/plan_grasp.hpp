// From a camera image to Baxter joint motion in one call: the detector's best grasp (in image
// coordinates), its depth (the median over its middle third in a depth image, or a fixed table
// distance without one), the calibrated camera-to-robot mapping, IK and the safe trajectory -
// or a typed reason why not (no grasp above the threshold, depth missing, nothing above the
// table, beyond the arm's reach, not within the joint limits).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/grasp/detect.hpp"
#include "vqgrasp/kinematics/baxter_model.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/grasp_target.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/trajectory.hpp"

namespace vqgrasp::robot {

/// What stays the same from grasp to grasp: the camera, its calibrated mapping and the arm.
struct RobotSetup {
  kinematics::CameraModel camera;
  kinematics::GraspMapping mapping;
  kinematics::ArmModel arm;
};

/// Reads the camera and mapping files (FileError naming the file) and the arm's chain.
RobotSetup load_robot_setup(const std::string& camera_file, const std::string& mapping_file,
                            kinematics::Arm arm);

enum class PlanStatus {
  kPlanned,
  kNoGrasp,       ///< no grasp, or the best one's quality does not exceed min_quality
  kDepthMissing,  ///< no valid depth where it is needed, and nothing given instead
  kBelowTable,    ///< the grasp centre is not min_object_height_m above the table
  kUnreachable,   ///< a pose of the plan is beyond the arm's reach
  kJointLimits,   ///< in reach, but no joint vector (or continuous path) within the limits
};

/// "planned", "no_grasp", "depth_missing", "below_table", "unreachable", "joint_limits".
const char* to_string(PlanStatus status);

struct GraspPlanOptions {
  /// The best grasp's quality must exceed this (the detector's own peak threshold by default).
  double min_quality = grasp::PeakOptions{}.threshold;
  /// Without a depth image: the camera's depth (metres along the optical axis) of the table at
  /// the grasp centre...
  std::optional<double> table_distance_m;
  /// ...and the height of the grasp centre (the object's top) above the table. Both are needed
  /// then; with a depth image they are not used.
  std::optional<double> object_height_m;
  /// Less than this between the grasp centre and the table is nothing to grasp (the depth
  /// image's noise on a bare table would otherwise plan a grasp that scrapes it).
  double min_object_height_m = 0.01;
  /// The safe trajectory. trajectory.table_z is the table's height in base; left unset, it comes
  /// from the depth image under the jaws (jaw_depth). trajectory.frame left empty is the arm's
  /// <arm>_fingertip: the grasp point lies between the fingertips.
  kinematics::PlanOptions trajectory;
};

struct GraspPlanResult {
  PlanStatus status = PlanStatus::kNoGrasp;
  std::string reason;                         ///< why not, with the values at fault; "" if planned
  std::optional<grasp::DetectedGrasp> grasp;  ///< the grasp planned for: the detector's best
  double depth_m = 0.0;                       ///< camera depth used at the grasp centre
  int depth_pixels = 0;                       ///< pixels of its median (0: the table distance)
  double table_z = 0.0;                       ///< the table's height in base
  double object_height_m = 0.0;               ///< grasp centre above the table
  kinematics::RobotGrasp target;              ///< the mapped grasp (base frame)
  kinematics::GraspPlan plan;                 ///< the safe grasp; no waypoints unless planned

  bool planned() const { return status == PlanStatus::kPlanned; }
};

/// Plans the best of `grasps` (best first, image coordinates of the camera). `depth` is CV_32FC1
/// metres of the camera's size, or empty. ValueError for a depth image whose size is not the
/// camera's or options that do not fit; every other failure is a status with its reason.
GraspPlanResult plan_grasp(const RobotSetup& setup, const std::vector<grasp::DetectedGrasp>& grasps,
                           const cv::Mat& depth, const GraspPlanOptions& options = {});

/// A detection and the plan of its best grasp.
struct ImagePlan {
  detect::Detection detection;
  GraspPlanResult result;
};

/// detect::detect_in_window on the image (the same grasps as predict_grasp for the same window),
/// then plan_grasp. `bgr` (CV_8UC3) must have the camera's size (ValueError naming both).
ImagePlan plan_grasp(const RobotSetup& setup, const detect::GraspDetector& detector,
                     const cv::Mat& bgr, const cv::Mat& depth,
                     const detect::DetectionWindow& window = {},
                     const GraspPlanOptions& options = {});

}  // namespace vqgrasp::robot
