// Planning the safe top-down grasp as sampled Cartesian segments solved by warm-started IK.
#include "vqgrasp/kinematics/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vqgrasp/kinematics/gripper.hpp"
#include "vqgrasp/kinematics/plan_error.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {
namespace {

class Planner {
 public:
  Planner(const ArmModel& model, const PlanOptions& options, GraspPlan& plan)
      : model_(model), options_(options), plan_(plan) {}

  void start(const JointVector& q) { push("home", q, 0.0); }

  // Samples the straight segment from the last pose to `target` (slerp for the rotation); the
  // last sample takes `final_joints` when given (the redundant arm has many joint vectors per
  // pose, and home is one particular one).
  void move_to(const std::string& phase, const Pose& target,
               const std::optional<JointVector>& final_joints = std::nullopt) {
    const Waypoint& last = plan_.waypoints.back();
    const Eigen::Quaterniond from(last.pose.rotation), to(target.rotation);
    const double distance = (target.position - last.pose.position).norm();
    const double angle = from.angularDistance(to);
    // At least one sample period, so that time always advances (even for a segment of length 0).
    const double seconds = std::max(
        {distance / options_.linear_speed, angle / options_.angular_speed, 1.0 / options_.rate_hz});
    const int samples = std::max(1, static_cast<int>(std::ceil(seconds * options_.rate_hz)));
    const Eigen::Vector3d origin = last.pose.position;
    const double t0 = last.time_s;
    // The segment's end first, so that a target out of reach is named as such rather than the
    // first sample on the way that the arm cannot follow.
    if (!final_joints) solve(phase, target, last.joints);
    for (int k = 1; k <= samples; ++k) {
      const double s = static_cast<double>(k) / samples;
      const Pose pose{origin + s * (target.position - origin),
                      from.slerp(s, to).toRotationMatrix()};
      const JointVector previous = plan_.waypoints.back().joints;
      const JointVector q =
          k == samples && final_joints ? *final_joints : solve(phase, pose, previous);
      const double step = (q - previous).cwiseAbs().maxCoeff();
      if (step > options_.max_joint_step_rad) {
        char message[240];
        std::snprintf(message, sizeof message,
                      "plan: phase %s needs a joint step of %.3f rad at sample %d of %d (maximum "
                      "%.3f rad): no continuous path within the joint limits",
                      phase.c_str(), step, k, samples, options_.max_joint_step_rad);
        throw PlanError(PlanFailure::kJointLimits, message);
      }
      push(phase, q, t0 + s * seconds);
    }
  }

  void dwell(const std::string& phase, double seconds, bool closed) {
    const Waypoint last = plan_.waypoints.back();
    push(phase, last.joints, last.time_s + seconds);
    plan_.waypoints.back().gripper_closed = closed;
  }

  bool closed() const { return !plan_.waypoints.empty() && plan_.waypoints.back().gripper_closed; }

 private:
  // IK of one pose; a failure is kUnreachable when the pose lies outside the ball the arm can
  // reach at all, else kJointLimits.
  JointVector solve(const std::string& phase, const Pose& pose, const JointVector& seed) const {
    const IkResult r = solve_ik(model_, pose, plan_.frame, seed, options_.ik);
    if (r.success) return r.joints;
    const ArmModel::Reach reach = model_.reach(plan_.frame);
    const double distance = (pose.position - reach.centre).norm();
    const bool beyond = distance > reach.radius;
    char message[400];
    std::snprintf(
        message, sizeof message,
        "plan: no IK solution for phase %s of the %s arm: %s at (%.4f, %.4f, %.4f) is "
        "%.3f m from the shoulder, %s (%.3f m); best reached %.4f m and %.3f deg away",
        phase.c_str(), arm_name(model_.arm()), plan_.frame.c_str(), pose.position.x(),
        pose.position.y(), pose.position.z(), distance,
        beyond ? "beyond the arm's reach" : "within reach but not within the joint limits",
        reach.radius, r.position_error_m, rad_to_deg(r.orientation_error_rad));
    throw PlanError(beyond ? PlanFailure::kUnreachable : PlanFailure::kJointLimits, message);
  }

  void push(const std::string& phase, const JointVector& q, double time) {
    Waypoint w;
    w.time_s = time;
    w.phase = phase;
    w.joints = q;
    w.pose = model_.forward(q, plan_.frame);
    w.gripper_closed = closed();
    plan_.waypoints.push_back(w);
  }

  const ArmModel& model_;
  const PlanOptions& options_;
  GraspPlan& plan_;
};

void check_options(const PlanOptions& o, double object_height) {
  if (!(object_height > 0.0)) throw ValueError("plan: object height must be positive");
  if (!(o.safe_height_m > 0.0)) throw ValueError("plan: safe height must be positive");
  if (!(o.depth_fraction >= 0.0 && o.depth_fraction <= 1.0))
    throw ValueError("plan: depth fraction must be in [0, 1]");
  if (!(o.rate_hz > 0.0 && o.linear_speed > 0.0 && o.angular_speed > 0.0))
    throw ValueError("plan: rate and speeds must be positive");
}

// The yaw of a rotation's x axis.
double yaw_of(const Eigen::Matrix3d& rotation) {
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

// The waypoints from home with the tool at `tool_yaw` at the grasp (top-down with the home yaw
// while travelling).
void plan_with_tool_yaw(const ArmModel& model, const Pose& grasp, const PlanOptions& options,
                        double tool_yaw, GraspPlan& plan) {
  plan.waypoints.clear();
  Planner planner(model, options, plan);
  planner.start(model.neutral());
  const Pose home = plan.waypoints.front().pose;
  const Eigen::Matrix3d travel = rpy_to_rotation(Rpy{kPi, 0.0, yaw_of(home.rotation)});
  const Eigen::Matrix3d at_grasp = rpy_to_rotation(Rpy{kPi, 0.0, tool_yaw});
  const Eigen::Vector3d above_grasp(grasp.position.x(), grasp.position.y(), plan.safe_z);
  // A home below the safe height first rises straight up; from a home above it the straight line
  // to the point above the grasp stays above the safe height anyway.
  const bool home_is_low = home.position.z() < plan.safe_z;
  const Pose above_home{Eigen::Vector3d(home.position.x(), home.position.y(), plan.safe_z),
                        home.rotation};

  if (home_is_low) planner.move_to("raise", above_home);
  planner.move_to("above", Pose{above_grasp, travel});
  planner.move_to("turn", Pose{above_grasp, at_grasp});
  planner.move_to(
      "descend",
      Pose{Eigen::Vector3d(grasp.position.x(), grasp.position.y(), plan.grasp_z), at_grasp});
  planner.dwell("close", options.close_seconds, true);
  planner.move_to("lift", Pose{above_grasp, at_grasp});
  if (home_is_low) {
    planner.move_to("return", above_home);
    planner.move_to("home", home, model.neutral());
  } else {
    planner.move_to("return", home, model.neutral());
  }
}

}  // namespace

GraspPlan plan_grasp(const ArmModel& model, const Pose& grasp, double object_height,
                     const PlanOptions& options) {
  check_options(options, object_height);
  GraspPlan plan;
  plan.frame = options.frame.empty() ? model.default_frame() : options.frame;
  plan.table_z = options.table_z.value_or(grasp.position.z() - object_height);
  plan.safe_z = plan.table_z + options.safe_height_m;
  plan.grasp_z = grasp.position.z() - options.depth_fraction * object_height;
  if (plan.grasp_z < plan.table_z)
    throw PlanError(PlanFailure::kBelowTable,
                    "plan: the grasp height " + std::to_string(plan.grasp_z) +
                        " m is below the table at " + std::to_string(plan.table_z) + " m");
  if (plan.grasp_z > plan.safe_z)
    throw ValueError("plan: the grasp height " + std::to_string(plan.grasp_z) +
                     " m is above the safe height " + std::to_string(plan.safe_z) + " m");

  // The jaws are symmetric: of the two tool yaws that close along the grasp's x axis (the
  // tool's y axis there) the one nearer home's comes first, the other when the first has no path
  // within the joint limits.
  const double home_yaw = yaw_of(model.forward(model.neutral(), plan.frame).rotation);
  double tool_yaw = grasp_angle_of(grasp.rotation) + kClosingAxisYaw;
  tool_yaw += kPi * std::round((home_yaw - tool_yaw) / kPi);
  try {
    plan_with_tool_yaw(model, grasp, options, tool_yaw, plan);
  } catch (const PlanError& first) {
    if (first.failure() != PlanFailure::kJointLimits) throw;
    try {
      plan_with_tool_yaw(model, grasp, options, tool_yaw + kPi, plan);
    } catch (const PlanError&) {
      throw PlanError(first.failure(),
                      std::string(first.what()) + " (nor with the jaws turned a half turn)");
    }
  }
  return plan;
}

}  // namespace vqgrasp::kinematics
