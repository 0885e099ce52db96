// Either kind of camera-to-robot grasp mapping (the paper's affine T_m or the rigid fit), saved
// to and loaded from OpenCV FileStorage YAML, applied, and scored per observation.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "vqgrasp/kinematics/affine_mapping.hpp"
#include "vqgrasp/kinematics/rigid_mapping.hpp"

namespace vqgrasp::kinematics {

using GraspMapping = std::variant<AffineMapping, RigidMapping>;

/// "affine" or "rigid".
const char* mapping_kind(const GraspMapping& mapping);
Vector7d apply_mapping(const GraspMapping& mapping, const Vector7d& camera);

/// YAML with `kind: affine` (T_m, rank, undetermined directions, solver) or `kind: rigid`
/// (rotation, translation, yaw_offset).
void save_mapping(const GraspMapping& mapping, const std::string& path);
/// Throws FileError naming the file (and line of a YAML syntax error) or the bad key.
GraspMapping load_mapping(const std::string& path);

/// How far a mapped camera pose lands from the observed robot pose.
struct MappingResidual {
  double position_m = 0.0;
  double orientation_rad = 0.0;  ///< grasp_orientation_error (a half turn about z is no error)
};

std::vector<MappingResidual> mapping_residuals(const GraspMapping& mapping,
                                               const std::vector<Observation>& observations);

/// Root mean square of each part (zeros for an empty list).
MappingResidual rms(const std::vector<MappingResidual>& residuals);

}  // namespace vqgrasp::kinematics
