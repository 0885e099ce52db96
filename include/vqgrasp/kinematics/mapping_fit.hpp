// The comparison calibrate_mapping reports: T_m fitted by the chosen solver (checked against the
// dense decomposition), the rigid mapping and the unconstrained 7x7 linear one, each scored on
// the fitted observations and on an optional held-out set; as JSON, text and a residual table.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vqgrasp/kinematics/least_squares.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"

namespace vqgrasp::kinematics {

struct MappingCandidate {
  std::string name;  ///< "affine", "rigid", "linear7x7"
  GraspMapping mapping;
};

struct MappingFit {
  AffineMapping affine;                     ///< T_m by options.method
  double dense_check_max_difference = 0.0;  ///< max |T_m - T_m by the dense decomposition|
  RigidMapping rigid;
  std::vector<MappingCandidate> candidates;  ///< affine, rigid, linear7x7, in table order
  /// "fit" (the observations fitted) and, when given, "check" (held out).
  std::vector<std::pair<std::string, std::vector<Observation>>> sets;
};

/// Fits the three mappings to `fit`; `check`, when given, is scored but not fitted.
MappingFit fit_mappings(const std::vector<Observation>& fit,
                        const std::optional<std::vector<Observation>>& check,
                        const LeastSquaresOptions& options);

/// {"observations", "solver", "rank", "unknowns", "undetermined": [{"description", "weights"}],
///  "dense_check_max_difference", "rigid": {"yaw_offset_rad", "translation"},
///  "rms": {set: {candidate: {"position_m", "orientation_deg"}}}}, compact.
std::string to_json(const MappingFit& fit);
/// The solver and rank line, the undetermined directions, then rms residuals in mm and degrees.
std::string to_text(const MappingFit& fit);
/// CSV "set,index,<candidate>_position_mm,<candidate>_orientation_deg,..." per observation.
std::string residual_table(const MappingFit& fit);

}  // namespace vqgrasp::kinematics
