// Baxter arm chains from the committed table: forward kinematics and geometric Jacobian.
#include "vqgrasp/kinematics/baxter_model.hpp"

#include "csv_table.hpp"
#include "vqgrasp/support/data_paths.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {

const char* arm_name(Arm arm) {
  return arm == Arm::kLeft ? "left" : "right";
}

Arm parse_arm(const std::string& name) {
  if (name == "left") return Arm::kLeft;
  if (name == "right") return Arm::kRight;
  throw ValueError("arm '" + name + "' is neither 'left' nor 'right'");
}

std::string default_arm_table() {
  return data_file("robots/baxter_arms.csv").string();
}

namespace {
const std::vector<std::string> kHeader{"arm",    "name",   "type",  "parent", "child",   "x",
                                       "y",      "z",      "roll",  "pitch",  "yaw",     "axis_x",
                                       "axis_y", "axis_z", "lower", "upper",  "velocity"};
const char* const kJointSuffixes[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
}  // namespace

ArmModel ArmModel::load(Arm arm, const std::string& table_path) {
  const detail::CsvTable table(table_path, kHeader);
  ArmModel model;
  model.arm_ = arm;
  const std::string side = arm_name(arm);
  std::string previous_child = "base";
  int joints = 0;
  for (const detail::CsvRow& row : table.rows()) {
    if (table.text(row, 0) != side) continue;
    const std::string& name = table.text(row, 1);
    const std::string& type = table.text(row, 2);
    const std::string& parent = table.text(row, 3);
    double v[12];
    for (int i = 0; i < 12; ++i) v[i] = table.number(row, 5 + i);
    const Pose origin{Eigen::Vector3d(v[0], v[1], v[2]), rpy_to_rotation(Rpy{v[3], v[4], v[5]})};
    if (type == "tool") {
      std::size_t index = model.chain_.size();
      for (std::size_t i = 0; i < model.chain_.size(); ++i)
        if (model.chain_[i].child == parent) index = i;
      if (index == model.chain_.size())
        throw FileError(table_path, "tool frame " + name + " hangs off unknown link " + parent,
                        row.line);
      model.frames_.push_back(Frame{table.text(row, 4), index, origin});
      continue;
    }
    if (parent != previous_child)
      throw FileError(
          table_path,
          name + ": parent " + parent + " does not continue the chain at " + previous_child,
          row.line);
    Link link{table.text(row, 4), origin, Eigen::Vector3d::Zero()};
    if (type == "revolute") {
      if (joints == 7) throw FileError(table_path, "more than 7 revolute joints", row.line);
      const std::string expected = side + "_" + kJointSuffixes[joints];
      if (name != expected)
        throw FileError(table_path, "joint " + name + " where " + expected + " was expected",
                        row.line);
      link.axis = Eigen::Vector3d(v[6], v[7], v[8]);
      if (std::abs(link.axis.norm() - 1.0) > 1e-9)
        throw FileError(table_path, name + ": axis is not a unit vector", row.line);
      if (!(v[9] < v[10]) || !(v[11] > 0.0))
        throw FileError(table_path, name + ": needs lower < upper and a positive velocity",
                        row.line);
      model.joint_names_.push_back(name);
      model.lower_(joints) = v[9];
      model.upper_(joints) = v[10];
      model.velocity_(joints) = v[11];
      ++joints;
    } else if (type != "fixed") {
      throw FileError(table_path, "type '" + type + "' is not fixed, revolute or tool", row.line);
    }
    model.chain_.push_back(link);
    model.frames_.push_back(Frame{link.child, model.chain_.size() - 1, Pose{}});
    previous_child = link.child;
  }
  if (joints != 7 || previous_child != side + "_hand")
    throw FileError(table_path, "the " + side +
                                    " chain must run from base through 7 revolute "
                                    "joints to " +
                                    side + "_hand (found " + std::to_string(joints) +
                                    " joints, ending at " + previous_child + ")");
  return model;
}

JointVector ArmModel::neutral() const {
  JointVector q;
  q << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
  return q;
}

std::vector<std::string> ArmModel::frame_names() const {
  std::vector<std::string> names;
  for (const Frame& f : frames_) names.push_back(f.name);
  return names;
}

std::string ArmModel::default_frame() const {
  return std::string(arm_name(arm_)) + "_gripper";
}

bool ArmModel::within_limits(const JointVector& q, double tolerance) const {
  return (q.array() >= lower_.array() - tolerance).all() &&
         (q.array() <= upper_.array() + tolerance).all();
}

JointVector ArmModel::clamp(const JointVector& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

const ArmModel::Frame& ArmModel::frame(const std::string& name) const {
  for (const Frame& f : frames_)
    if (f.name == name) return f;
  std::string known;
  for (const std::string& f : frame_names()) known += (known.empty() ? "" : ", ") + f;
  throw ValueError("unknown frame '" + name + "' of the " + arm_name(arm_) +
                   " arm (known: " + known + ")");
}

std::vector<Pose> ArmModel::link_poses(const JointVector& q, std::size_t last) const {
  std::vector<Pose> poses;
  Pose current;
  int joint = 0;
  for (std::size_t i = 0; i <= last; ++i) {
    current = current * chain_[i].origin;
    if (!chain_[i].axis.isZero())
      current.rotation =
          current.rotation * Eigen::AngleAxisd(q(joint++), chain_[i].axis).toRotationMatrix();
    poses.push_back(current);
  }
  return poses;
}

Pose ArmModel::forward(const JointVector& q, const std::string& frame_name) const {
  const Frame& f = frame(frame_name);
  return link_poses(q, f.after_link).back() * f.offset;
}

ArmJacobian ArmModel::jacobian(const JointVector& q, const std::string& frame_name) const {
  const Frame& f = frame(frame_name);
  const std::vector<Pose> poses = link_poses(q, chain_.size() - 1);
  const Eigen::Vector3d tip = (poses[f.after_link] * f.offset).position;
  ArmJacobian j = ArmJacobian::Zero();
  int joint = 0;
  for (std::size_t i = 0; i < chain_.size(); ++i) {
    if (chain_[i].axis.isZero()) continue;
    if (i <= f.after_link) {
      const Eigen::Vector3d axis = poses[i].rotation * chain_[i].axis;
      j.block<3, 1>(0, joint) = axis.cross(tip - poses[i].position);
      j.block<3, 1>(3, joint) = axis;
    }
    ++joint;
  }
  return j;
}

ArmModel::Reach ArmModel::reach(const std::string& frame_name) const {
  const Frame& f = frame(frame_name);
  std::size_t first = 0;
  while (chain_[first].axis.isZero()) ++first;  // load() guarantees 7 revolute joints
  Reach r;
  if (f.after_link < first) {  // a frame fixed in base, before the first joint
    r.centre = forward(JointVector::Zero(), frame_name).position;
    return r;
  }
  r.centre = link_poses(JointVector::Zero(), first).back().position;
  for (std::size_t i = first + 1; i <= f.after_link; ++i)
    r.radius += chain_[i].origin.position.norm();
  r.radius += f.offset.position.norm();
  return r;
}

}  // namespace vqgrasp::kinematics
