// The robot half: vqgrasp.Baxter (forward and inverse kinematics of one arm) and
// vqgrasp.plan_grasp (an image to Baxter's safe grasp as joint waypoints in numpy arrays).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "model.hpp"
#include "vqgrasp/kinematics/baxter_model.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/ik.hpp"
#include "vqgrasp/robot/plan_grasp.hpp"
#include "vqgrasp/robot/plan_report.hpp"

namespace vqgrasp::python {
namespace {
namespace fs = std::filesystem;
namespace kin = kinematics;

using Vector = std::vector<double>;

kin::JointVector joints_of(const Vector& values, const char* name) {
  if (values.size() != 7)
    throw ValueError(std::string(name) +
                     ": expected 7 joint angles (s0, s1, e0, e1, w0, w1, w2), "
                     "got " +
                     std::to_string(values.size()));
  return Eigen::Map<const kin::JointVector>(values.data());
}

py::tuple pose_tuple(const kin::Pose& pose) {
  const kin::Quaternion q = pose.quaternion();
  return py::make_tuple(py::array_t<double>(3, pose.position.data()),
                        py::array_t<double>(4, std::array<double, 4>{q.x, q.y, q.z, q.w}.data()));
}

struct Plan {
  robot::RobotSetup setup;
  robot::ImagePlan planned;
};

py::object parsed_json(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<kin::ArmModel>(m, "Baxter", R"(One Baxter arm's kinematics (7 revolute joints s0,
s1, e0, e1, w0, w1, w2, radians; poses in the URDF's base frame, metres, quaternions x, y, z, w).

``Baxter(arm='left')``; ``fk(joints, frame=None)`` and ``ik(position, quaternion, frame=None,
seed=None)`` as baxter_kinematics fk and ik (frame: the arm's <arm>_gripper by default).)")
      .def(
          py::init([](const std::string& arm) { return kin::ArmModel::load(kin::parse_arm(arm)); }),
          py::arg("arm") = "left")
      .def_property_readonly(
          "arm", [](const kin::ArmModel& a) { return std::string(kin::arm_name(a.arm())); },
          "'left' or 'right'.")
      .def_property_readonly("joint_names", &kin::ArmModel::joint_names, "The joints, in order.")
      .def_property_readonly(
          "lower", [](const kin::ArmModel& a) -> Eigen::VectorXd { return a.lower(); },
          "The lower joint limits (radians).")
      .def_property_readonly(
          "upper", [](const kin::ArmModel& a) -> Eigen::VectorXd { return a.upper(); },
          "The upper joint limits (radians).")
      .def_property_readonly(
          "neutral", [](const kin::ArmModel& a) -> Eigen::VectorXd { return a.neutral(); },
          "baxter_interface's neutral pose.")
      .def_property_readonly("frames", &kin::ArmModel::frame_names, "Every frame fk knows.")
      .def_property_readonly("default_frame", &kin::ArmModel::default_frame, "<arm>_gripper.")
      .def(
          "fk",
          [](const kin::ArmModel& a, const Vector& joints,
             const std::optional<std::string>& frame) {
            const kin::JointVector q = joints_of(joints, "joints");
            kin::Pose pose;
            {
              py::gil_scoped_release release;
              pose = a.forward(q, frame.value_or(a.default_frame()));
            }
            return pose_tuple(pose);
          },
          py::arg("joints"), py::arg("frame") = py::none(),
          "(position (3,), quaternion (4,)) of the frame for 7 joint angles.")
      .def(
          "ik",
          [](const kin::ArmModel& a, const Vector& position, const Vector& quaternion,
             const std::optional<std::string>& frame, const std::optional<Vector>& seed) {
            if (position.size() != 3) throw ValueError("position: expected (x, y, z)");
            if (quaternion.size() != 4) throw ValueError("quaternion: expected (qx, qy, qz, qw)");
            std::optional<kin::JointVector> start;
            if (seed) start = joints_of(*seed, "seed");
            const kin::Quaternion q =
                kin::canonical({quaternion[0], quaternion[1], quaternion[2], quaternion[3]});
            const kin::Pose target =
                kin::make_pose(Eigen::Vector3d(position[0], position[1], position[2]), q);
            py::gil_scoped_release release;
            const kin::JointVector joints =
                kin::solve_ik_or_throw(a, target, frame.value_or(a.default_frame()), start);
            return Eigen::VectorXd(joints);
          },
          py::arg("position"), py::arg("quaternion"), py::arg("frame") = py::none(),
          py::arg("seed") = py::none(),
          "7 joint angles within the limits that reach the pose (ValueError when none does).")
      .def("__repr__", [](const kin::ArmModel& a) {
        return std::string("<vqgrasp.Baxter ") + kin::arm_name(a.arm()) + " arm>";
      });

  py::class_<Plan>(m, "GraspPlan", R"(An image's best grasp planned as Baxter's safe grasp.

``planned`` tells whether it could be; ``status`` and ``reason`` say why not. The waypoints are
numpy arrays: ``times`` (N,), ``joints`` (N, 7), ``positions`` (N, 3) of the tool frame,
``gripper_closed`` (N,), with ``phases`` naming each.)")
      .def_property_readonly(
          "planned", [](const Plan& p) { return p.planned.result.planned(); },
          "True when a safe grasp was planned.")
      .def_property_readonly(
          "status",
          [](const Plan& p) { return std::string(robot::to_string(p.planned.result.status)); },
          "planned, no_grasp, depth_missing, below_table, unreachable or joint_limits.")
      .def_property_readonly(
          "reason", [](const Plan& p) { return p.planned.result.reason; },
          "Why not ('' if planned).")
      .def_property_readonly(
          "grasp",
          [](const Plan& p) -> py::object {
            if (!p.planned.result.grasp) return py::none();
            return py::cast(*p.planned.result.grasp);
          },
          "The image grasp planned for (the detector's best), or None.")
      .def_property_readonly(
          "depth_m", [](const Plan& p) { return p.planned.result.depth_m; },
          "The camera depth used at the grasp centre.")
      .def_property_readonly(
          "table_z", [](const Plan& p) { return p.planned.result.table_z; },
          "The table's height in base.")
      .def_property_readonly(
          "times",
          [](const Plan& p) {
            Eigen::VectorXd t(p.planned.result.plan.waypoints.size());
            for (Eigen::Index i = 0; i < t.size(); ++i)
              t[i] = p.planned.result.plan.waypoints[static_cast<std::size_t>(i)].time_s;
            return t;
          },
          "Each waypoint's time in seconds.")
      .def_property_readonly(
          "joints",
          [](const Plan& p) {
            const auto& w = p.planned.result.plan.waypoints;
            Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> j(w.size(), 7);
            for (std::size_t i = 0; i < w.size(); ++i)
              j.row(static_cast<Eigen::Index>(i)) = w[i].joints.transpose();
            return j;
          },
          "(N, 7) joint angles in radians.")
      .def_property_readonly(
          "positions",
          [](const Plan& p) {
            const auto& w = p.planned.result.plan.waypoints;
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> x(w.size(), 3);
            for (std::size_t i = 0; i < w.size(); ++i)
              x.row(static_cast<Eigen::Index>(i)) = w[i].pose.position.transpose();
            return x;
          },
          "(N, 3) tool-frame positions in metres (base frame).")
      .def_property_readonly(
          "gripper_closed",
          [](const Plan& p) {
            const auto& w = p.planned.result.plan.waypoints;
            py::array_t<bool> closed(static_cast<py::ssize_t>(w.size()));
            for (std::size_t i = 0; i < w.size(); ++i)
              closed.mutable_at(static_cast<py::ssize_t>(i)) = w[i].gripper_closed;
            return closed;
          },
          "(N,) whether the gripper is closed.")
      .def_property_readonly(
          "phases",
          [](const Plan& p) {
            std::vector<std::string> phases;
            for (const auto& w : p.planned.result.plan.waypoints) phases.push_back(w.phase);
            return phases;
          },
          "Each waypoint's phase: home, above, turn, descend, close, lift, return, ...")
      .def(
          "as_dict",
          [](const Plan& p) { return parsed_json(robot::to_json(p.setup, p.planned.result)); },
          "The plan as plan_grasp --json prints it.")
      .def(
          "waypoints_csv",
          [](const Plan& p) { return robot::waypoints_csv(p.setup.arm, p.planned.result.plan); },
          "plan_grasp --csv's text.")
      .def("__repr__", [](const Plan& p) {
        return "<vqgrasp.GraspPlan " + std::string(robot::to_string(p.planned.result.status)) +
               ", " + std::to_string(p.planned.result.plan.waypoints.size()) + " waypoints>";
      });

  const robot::GraspPlanOptions defaults;
  m.def(
      "plan_grasp",
      [](const Model& model, const py::array& rgb, const py::object& depth, const fs::path& mapping,
         const std::optional<fs::path>& camera, const std::string& arm,
         std::optional<double> table_distance, std::optional<double> object_height,
         std::optional<double> table_z, double min_quality, double safe_height,
         double depth_fraction, double rate, const std::string& frame,
         const std::optional<std::vector<double>>& roi,
         const std::optional<std::vector<double>>& center, bool bgr) {
        const cv::Mat image = colour_image(rgb, "rgb", bgr);
        const cv::Mat d = depth_image(depth, "depth");
        const detect::DetectionWindow window = window_of(roi, center);
        robot::GraspPlanOptions options;
        options.table_distance_m = table_distance;
        options.object_height_m = object_height;
        options.trajectory.table_z = table_z;
        options.min_quality = min_quality;
        options.trajectory.safe_height_m = safe_height;
        options.trajectory.depth_fraction = depth_fraction;
        options.trajectory.rate_hz = rate;
        options.trajectory.frame = frame;
        py::gil_scoped_release release;
        Plan plan{robot::load_robot_setup(camera ? camera->string() : kin::default_camera_file(),
                                          mapping.string(), kin::parse_arm(arm)),
                  {}};
        plan.planned = robot::plan_grasp(plan.setup, *model.detector, image, d, window, options);
        return plan;
      },
      py::arg("model"), py::arg("rgb"), py::arg("depth") = py::none(), py::kw_only(),
      py::arg("mapping"), py::arg("camera") = py::none(), py::arg("arm") = "left",
      py::arg("table_distance") = py::none(), py::arg("object_height") = py::none(),
      py::arg("table_z") = py::none(), py::arg("min_quality") = defaults.min_quality,
      py::arg("safe_height") = defaults.trajectory.safe_height_m,
      py::arg("depth_fraction") = defaults.trajectory.depth_fraction,
      py::arg("rate") = defaults.trajectory.rate_hz, py::arg("frame") = "",
      py::arg("roi") = py::none(), py::arg("center") = py::none(), py::arg("bgr") = false,
      R"(Detects the best grasp in a camera image and plans Baxter's safe grasp of it, as
plan_grasp does.

``mapping``: the camera-to-robot mapping YAML (calibrate_mapping); ``camera``: the camera YAML
(default: the shipped RealSense D435 at 640 x 480; the image must have its size). The grasp's
depth is the median of ``depth`` over its middle third, or, without a depth image,
``table_distance`` (the camera's depth of the table) and ``object_height``. Returns a GraspPlan;
a grasp that cannot be planned is a status with its reason, not an exception.)");
}

}  // namespace vqgrasp::python
