// The fk, ik and plan reports of baxter_kinematics.
#include "vqgrasp/kinematics/arm_report.hpp"

#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {
namespace {
using nlohmann::json;

json pose_json(const Pose& pose) {
  const Quaternion q = pose.quaternion();  // canonical: qw >= 0
  return {{"position", {pose.position.x(), pose.position.y(), pose.position.z()}},
          {"orientation", {q.x, q.y, q.z, q.w}}};
}

json vector_json(const JointVector& q) {
  return std::vector<double>(q.data(), q.data() + 7);
}
}  // namespace

std::string fk_json(const ArmModel& model, const std::string& frame, const JointVector& joints,
                    const Pose& pose) {
  json out = pose_json(pose);
  out["arm"] = arm_name(model.arm());
  out["frame"] = frame;
  out["joints"] = vector_json(joints);
  out["within_limits"] = model.within_limits(joints);
  return out.dump();
}

std::string fk_text(const std::string& frame, const Pose& pose) {
  const Quaternion q = pose.quaternion();
  const Rpy rpy = rotation_to_rpy(pose.rotation);
  std::ostringstream out;
  out << "frame       " << frame << " in base\n"
      << std::fixed << std::setprecision(6) << "position    " << pose.position.x() << " "
      << pose.position.y() << " " << pose.position.z() << " m\n"
      << "orientation " << q.x << " " << q.y << " " << q.z << " " << q.w << " (qx qy qz qw)\n"
      << "rpy         " << rpy.roll << " " << rpy.pitch << " " << rpy.yaw << " rad\n";
  return out.str();
}

IkReport ik_report(const ArmModel& model, const Pose& target, const std::string& frame,
                   const JointVector& joints) {
  const Pose reached = model.forward(joints, frame);
  return {joints, (reached.position - target.position).norm(),
          rad_to_deg(rotation_angle_between(reached.rotation, target.rotation))};
}

std::string ik_json(const ArmModel& model, const std::string& frame, const IkReport& report) {
  return json{{"arm", arm_name(model.arm())},
              {"frame", frame},
              {"joint_names", model.joint_names()},
              {"joints", vector_json(report.joints)},
              {"position_error_m", report.position_error_m},
              {"orientation_error_deg", report.orientation_error_deg}}
      .dump();
}

std::string ik_text(const ArmModel& model, const IkReport& report) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(6);
  for (int i = 0; i < 7; ++i) out << model.joint_names()[i] << " " << report.joints(i) << "\n";
  out << "position error " << report.position_error_m << " m, orientation error "
      << report.orientation_error_deg << " deg\n";
  return out.str();
}

std::string plan_json(const ArmModel& model, const std::string& mapping_kind,
                      const RobotGrasp& grasp, const GraspPlan& plan) {
  json waypoints = json::array();
  for (const Waypoint& w : plan.waypoints) {
    json item = pose_json(w.pose);
    item["time_s"] = w.time_s;
    item["phase"] = w.phase;
    item["joints"] = vector_json(w.joints);
    item["gripper"] = w.gripper_closed ? "closed" : "open";
    waypoints.push_back(item);
  }
  json grasp_json = pose_json(grasp.pose);
  grasp_json["opening_m"] = grasp.opening_m;
  return json{{"arm", arm_name(model.arm())}, {"frame", plan.frame},
              {"mapping", mapping_kind},      {"joint_names", model.joint_names()},
              {"grasp", grasp_json},          {"table_z", plan.table_z},
              {"safe_z", plan.safe_z},        {"grasp_z", plan.grasp_z},
              {"waypoints", waypoints}}
      .dump();
}

std::string plan_text(const RobotGrasp& grasp, const GraspPlan& plan) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << "grasp in base: " << grasp.pose.position.x() << " "
      << grasp.pose.position.y() << " " << grasp.pose.position.z() << " m, angle "
      << grasp_angle_of(grasp.pose.rotation) << " rad, opening " << grasp.opening_m
      << " m\ntable z " << plan.table_z << ", safe z " << plan.safe_z << ", grasp z "
      << plan.grasp_z << " (" << plan.frame << ")\n"
      << "time_s phase gripper x y z | joints\n";
  for (const Waypoint& w : plan.waypoints) {
    out << w.time_s << " " << w.phase << " " << (w.gripper_closed ? "closed" : "open") << " "
        << w.pose.position.x() << " " << w.pose.position.y() << " " << w.pose.position.z() << " |";
    for (int i = 0; i < 7; ++i) out << " " << w.joints(i);
    out << "\n";
  }
  return out.str();
}

}  // namespace vqgrasp::kinematics
