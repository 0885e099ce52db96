// The paper's grasp-pose mapping R = T_m C made sound: the camera 7-vector C extended by a
// constant 1 (so a translation is representable), T_m (7 x 8) as the minimum-norm least-squares
// fit over the observations, with the numerical rank and the input directions the observations
// never excite reported (their coefficients are left at zero, never guessed).
#pragma once

#include <string>
#include <vector>

#include "vqgrasp/kinematics/least_squares.hpp"
#include "vqgrasp/kinematics/observations.hpp"

namespace vqgrasp::kinematics {

/// Names of the 8 inputs of T_m: cx, cy, cz, cqx, cqy, cqz, cqw, 1.
const std::vector<std::string>& affine_input_names();

/// A direction of the 8-D input space that the observations leave undetermined.
struct UndeterminedDirection {
  std::vector<double> weights;  ///< 8 values, unit length
  std::string description;      ///< e.g. "cqz" or "0.71*cx - 0.71*cz"
};

struct AffineMapping {
  Eigen::MatrixXd t;  ///< 7 x 8
  /// Numerical rank of the stacked system (7 observations' rows each, 56 unknowns): 7 times the
  /// rank of the inputs.
  Eigen::Index rank = 0;
  std::vector<UndeterminedDirection> undetermined;
  LeastSquaresMethod method = LeastSquaresMethod::kDenseCod;

  /// T_m [c; 1] with the quaternion part re-normalised; ValueError if it maps to a zero
  /// quaternion.
  Vector7d apply(const Vector7d& camera) const;
};

/// Fits T_m by stacking T_m [c_i; 1] = r_i for every observation into one sparse system in the
/// 56 entries of T_m and solving it with solve_min_norm. Requires at least one observation.
AffineMapping fit_affine_mapping(const std::vector<Observation>& observations,
                                 const LeastSquaresOptions& options = {});

/// The paper's own 7 x 7 form without the constant (kept to show why it cannot translate).
AffineMapping fit_linear_mapping(const std::vector<Observation>& observations,
                                 const LeastSquaresOptions& options = {});

}  // namespace vqgrasp::kinematics
