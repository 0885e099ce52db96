// Text forms of the reasons a grasp plan fails.
#include "vqgrasp/kinematics/plan_error.hpp"

namespace vqgrasp::kinematics {

const char* to_string(PlanFailure failure) {
  switch (failure) {
    case PlanFailure::kBelowTable:
      return "below_table";
    case PlanFailure::kUnreachable:
      return "unreachable";
    case PlanFailure::kJointLimits:
      return "joint_limits";
  }
  return "unknown";
}

}  // namespace vqgrasp::kinematics
