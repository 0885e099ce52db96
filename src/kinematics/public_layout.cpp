// A compile-time guard that the public types of vqgrasp::kinematics have a layout independent of
// the instruction set: the library is built with -march=native, its users with their own flags.
// Eigen aligns a fixed-size member to up to 64 bytes with AVX-512 when its size allows it; a type
// aligned to at most 16 bytes here (x86-64's baseline, SSE2) lays out the same under any -march.
#include "vqgrasp/kinematics/arm_report.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/ik.hpp"
#include "vqgrasp/kinematics/mapping_fit.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"

namespace vqgrasp::kinematics {
namespace {
template <typename... T>
constexpr bool isa_independent() {
  return ((alignof(T) <= 16) && ...);
}
static_assert(
    isa_independent<AffineMapping, IkReport, ArmModel, CameraModel, PixelGrasp, RobotGrasp,
                    IkOptions, IkResult, LeastSquaresSolution, MappingResidual, MappingFit,
                    Observation, Quaternion, Pose, RigidMapping, SyntheticScene, PlanOptions,
                    Waypoint, GraspPlan, JointVector>(),
    "a public kinematics type is over-aligned: its layout would depend on -march "
    "(use dynamic or non-vectorisable fixed-size Eigen members)");
}  // namespace
}  // namespace vqgrasp::kinematics
