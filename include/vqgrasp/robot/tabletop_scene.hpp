// A simulated tabletop for checking the whole chain: boxes of known size and pose standing on a
// table, seen by a pinhole camera at a known pose relative to Baxter's base (kinematics'
// SyntheticScene rig: 0.8 m above the table, looking down, tilted 3 degrees), ray-cast into a
// colour image and a depth image of the camera's size. Each box has one true grasp: across its
// narrow side at the centre of its top, known in the base frame and projected into the image.
// Deterministic in (seed, index).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "vqgrasp/grasp/rectangle.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/pose.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"

namespace vqgrasp::robot {

struct TabletopOptions {
  /// Camera pose in base (rig.camera_rotation, rig.camera_position), table height (rig.table_z),
  /// the region objects stand in (rig.x_min ... y_max) and the tallest object
  /// (rig.max_object_height): the scene the mapping is calibrated on.
  kinematics::SyntheticScene rig;
  int min_objects = 1, max_objects = 3;
  double min_length_m = 0.06, max_length_m = 0.14;
  double min_width_m = 0.03, max_width_m = 0.07;  ///< and at most 0.7 of the length
  double min_height_m = 0.03;                     ///< up to rig.max_object_height
  double grasp_margin_m = 0.02;                   ///< the true opening is the width plus this
  double jaw_m = 0.03;                            ///< finger size of the true grasp rectangle
  double depth_noise_m = 0.0015;                  ///< std. dev. of each depth pixel
  double depth_dropout = 0.02;                    ///< share of depth pixels that are holes (0)
  /// Every true grasp rectangle lies inside the centred square window of this side (the
  /// detector's default), at least border_px from its edges (GGCNN's peaks keep off borders).
  int window_px = 300;
  int border_px = 24;
};

/// A box standing on the table: centre of its footprint in base, yaw of its length axis.
struct TabletopObject {
  double x = 0.0, y = 0.0, yaw = 0.0;
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
};

struct TrueGrasp {
  kinematics::Pose pose;  ///< top centre; rotation (pi, 0, theta), x across the box's width
  double object_height_m = 0.0;
  double opening_m = 0.0;
  grasp::GraspRectangle rectangle;  ///< projected into the image (centre, angle, opening, jaw)
};

struct TabletopScene {
  cv::Mat image;                        ///< CV_8UC3, BGR
  cv::Mat depth;                        ///< CV_32FC1, metres along the optical axis; 0: a hole
  std::vector<TabletopObject> objects;  ///< at least one
  std::vector<TrueGrasp> grasps;        ///< one per object, in the same order
  double table_z = 0.0;                 ///< in base
};

/// The true grasps' rectangles, in order.
std::vector<grasp::GraspRectangle> true_rectangles(const TabletopScene& scene);

/// Throws ValueError when the options do not fit (sizes, counts, a window larger than the image)
/// or when no object can be placed with its grasp inside the window.
TabletopScene render_tabletop_scene(const kinematics::CameraModel& camera,
                                    const TabletopOptions& options, std::uint64_t seed, int index);

}  // namespace vqgrasp::robot
