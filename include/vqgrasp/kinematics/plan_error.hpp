// Why a safe grasp cannot be planned, as a type a caller can act on: the grasp lies below the
// table, a pose on the way is beyond the arm's reach, or it is within reach but no joint vector
// inside the limits (or no continuous path of them) reaches it.
#pragma once

#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {

enum class PlanFailure { kBelowTable, kUnreachable, kJointLimits };

/// "below_table", "unreachable", "joint_limits".
const char* to_string(PlanFailure failure);

/// A ValueError that says which PlanFailure it is; the message names the phase and the pose.
class PlanError : public ValueError {
 public:
  PlanError(PlanFailure failure, const std::string& message)
      : ValueError(message), failure_(failure) {}
  PlanFailure failure() const { return failure_; }

 private:
  PlanFailure failure_;
};

}  // namespace vqgrasp::kinematics
