// Inverse kinematics of a Baxter arm to a full 6-D pose (position + orientation) by damped least
// squares (Levenberg-Marquardt) within the joint limits, restarted from several seeds: the given
// seed first (a preference for staying near it), then neutral, then random joint vectors.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vqgrasp/kinematics/baxter_model.hpp"

namespace vqgrasp::kinematics {

struct IkOptions {
  double position_tolerance_m = 1e-5;
  double orientation_tolerance_rad = 1e-4;
  int max_iterations = 150;       ///< per seed
  int random_seeds = 60;          ///< after the given seed and neutral
  double max_step_rad = 0.3;      ///< largest joint change of one iteration
  std::uint64_t random_seed = 1;  ///< of the random restarts (results are deterministic)
};

struct IkResult {
  bool success = false;
  JointVector joints = JointVector::Zero();  ///< the best found, always within limits
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int attempts = 0;    ///< seeds tried
  int iterations = 0;  ///< over all seeds
};

/// Never throws for an unreachable pose: success is false and the errors are the best reached.
IkResult solve_ik(const ArmModel& model, const Pose& target, const std::string& frame,
                  const std::optional<JointVector>& seed = std::nullopt,
                  const IkOptions& options = {});

/// solve_ik, throwing ValueError that names the pose and the best errors when it fails.
JointVector solve_ik_or_throw(const ArmModel& model, const Pose& target, const std::string& frame,
                              const std::optional<JointVector>& seed = std::nullopt,
                              const IkOptions& options = {});

}  // namespace vqgrasp::kinematics
