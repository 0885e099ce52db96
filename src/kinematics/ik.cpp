// Damped-least-squares inverse kinematics with joint limits and restarts.
#include "vqgrasp/kinematics/ik.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {
namespace {

using Twist = Eigen::Matrix<double, 6, 1>;

// Position error then rotation error (axis * angle taking current to target), base frame.
Twist pose_error(const Pose& target, const Pose& current) {
  Twist e;
  e.head<3>() = target.position - current.position;
  const Eigen::AngleAxisd aa(target.rotation * current.rotation.transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

struct Attempt {
  JointVector q;
  Twist error;
  int iterations = 0;
};

Attempt descend(const ArmModel& model, const Pose& target, const std::string& frame,
                const JointVector& start, const IkOptions& options) {
  Attempt a{model.clamp(start), Twist::Zero(), 0};
  a.error = pose_error(target, model.forward(a.q, frame));
  double lambda = 1e-2;
  for (; a.iterations < options.max_iterations; ++a.iterations) {
    if (a.error.head<3>().norm() < options.position_tolerance_m &&
        a.error.tail<3>().norm() < options.orientation_tolerance_rad)
      break;
    const ArmJacobian j = model.jacobian(a.q, frame);
    const Eigen::Matrix<double, 6, 6> damped =
        j * j.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    JointVector step = j.transpose() * damped.ldlt().solve(a.error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > options.max_step_rad) step *= options.max_step_rad / largest;
    const JointVector q = model.clamp(a.q + step);
    const Twist error = pose_error(target, model.forward(q, frame));
    if (error.norm() < a.error.norm()) {
      a.q = q;
      a.error = error;
      lambda = std::max(lambda * 0.5, 1e-6);
    } else {
      lambda *= 4.0;
      if (lambda > 1e2) break;  // stuck (a limit or a singularity): let another seed try
    }
  }
  return a;
}

}  // namespace

IkResult solve_ik(const ArmModel& model, const Pose& target, const std::string& frame,
                  const std::optional<JointVector>& seed, const IkOptions& options) {
  std::vector<JointVector> starts;
  if (seed) starts.push_back(*seed);
  starts.push_back(model.neutral());
  std::mt19937_64 rng(options.random_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  IkResult result;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(starts.size()) + options.random_seeds; ++k) {
    JointVector start;
    if (k < static_cast<int>(starts.size())) {
      start = starts[k];
    } else {
      for (int i = 0; i < 7; ++i)
        start(i) = model.lower()(i) + (model.upper()(i) - model.lower()(i)) * unit(rng);
    }
    const Attempt a = descend(model, target, frame, start, options);
    ++result.attempts;
    result.iterations += a.iterations;
    const double p = a.error.head<3>().norm(), o = a.error.tail<3>().norm();
    const double score = p + o * 0.1;  // 1 rad weighs like 10 cm
    if (score < best) {
      best = score;
      result.joints = a.q;
      result.position_error_m = p;
      result.orientation_error_rad = o;
    }
    if (p < options.position_tolerance_m && o < options.orientation_tolerance_rad) {
      result.success = true;
      break;
    }
  }
  return result;
}

JointVector solve_ik_or_throw(const ArmModel& model, const Pose& target, const std::string& frame,
                              const std::optional<JointVector>& seed, const IkOptions& options) {
  const IkResult r = solve_ik(model, target, frame, seed, options);
  if (r.success) return r.joints;
  const Quaternion q = rotation_to_quaternion(target.rotation);
  char message[512];
  std::snprintf(message, sizeof message,
                "no IK solution within the joint limits of the %s arm for %s at position (%.4f, "
                "%.4f, %.4f) quaternion (%.4f, %.4f, %.4f, %.4f): best reached %.4f m and %.3f "
                "deg away after %d seeds",
                arm_name(model.arm()), frame.c_str(), target.position.x(), target.position.y(),
                target.position.z(), q.x, q.y, q.z, q.w, r.position_error_m,
                rad_to_deg(r.orientation_error_rad), r.attempts);
  throw ValueError(message);
}

}  // namespace vqgrasp::kinematics
