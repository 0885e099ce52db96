// A minimal reader of URDF <joint> elements (regular expressions over the XML text) and a
// hand-written homogeneous-matrix evaluation of a chain.
#include "urdf_chain.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace vqgrasp::kinematics::testing {
namespace {

std::string attribute(const std::string& element, const std::string& name) {
  std::smatch m;
  if (std::regex_search(element, m, std::regex("\\b" + name + "=\"([^\"]*)\""))) return m[1].str();
  return "";
}

void three(const std::string& text, double out[3]) {
  std::istringstream s(text);
  s >> out[0] >> out[1] >> out[2];
}

std::string tag(const std::string& body, const std::string& name) {
  std::smatch m;
  if (std::regex_search(body, m, std::regex("<" + name + "\\b[^>]*>"))) return m[0].str();
  return "";
}

// Rotation of rpy (fixed axes x, then y, then z), element by element.
Eigen::Matrix3d rpy_matrix(double r, double p, double y) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p),
               cy = std::cos(y), sy = std::sin(y);
  Eigen::Matrix3d m;
  m << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return m;
}

// Rodrigues' formula for a unit axis.
Eigen::Matrix3d axis_angle(const double a[3], double angle) {
  Eigen::Matrix3d k;
  k << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1 - std::cos(angle)) * k * k;
}

}  // namespace

UrdfChain::UrdfChain(const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) throw std::runtime_error("cannot read " + urdf_path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::regex joint_re(R"(<joint\b([^>]*)>([\s\S]*?)</joint>)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), joint_re);
       it != std::sregex_iterator(); ++it) {
    const std::string head = (*it)[1].str(), body = (*it)[2].str();
    UrdfJoint j;
    j.name = attribute(head, "name");
    j.type = attribute(head, "type");
    j.parent = attribute(tag(body, "parent"), "link");
    j.child = attribute(tag(body, "child"), "link");
    const std::string origin = tag(body, "origin");
    if (!origin.empty()) {
      three(attribute(origin, "xyz"), j.xyz);
      if (!attribute(origin, "rpy").empty()) three(attribute(origin, "rpy"), j.rpy);
    }
    if (!tag(body, "axis").empty()) three(attribute(tag(body, "axis"), "xyz"), j.axis);
    const std::string limit = tag(body, "limit");
    if (!limit.empty()) {
      j.lower = std::stod(attribute(limit, "lower"));
      j.upper = std::stod(attribute(limit, "upper"));
      j.velocity = std::stod(attribute(limit, "velocity"));
    }
    by_child_[j.child] = j;
  }
}

std::vector<UrdfJoint> UrdfChain::chain_to(const std::string& link) const {
  std::vector<UrdfJoint> reversed;
  std::string current = link;
  while (current != "base") {
    const auto it = by_child_.find(current);
    if (it == by_child_.end()) throw std::runtime_error("no joint has child " + current);
    reversed.push_back(it->second);
    current = it->second.parent;
  }
  return {reversed.rbegin(), reversed.rend()};
}

Eigen::Matrix4d UrdfChain::pose_of(const std::string& link,
                                   const std::map<std::string, double>& q) const {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (const UrdfJoint& j : chain_to(link)) {
    Eigen::Matrix4d origin = Eigen::Matrix4d::Identity();
    origin.topLeftCorner<3, 3>() = rpy_matrix(j.rpy[0], j.rpy[1], j.rpy[2]);
    origin.topRightCorner<3, 1>() = Eigen::Vector3d(j.xyz[0], j.xyz[1], j.xyz[2]);
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    if (j.type == "revolute") {
      const auto it = q.find(j.name);
      motion.topLeftCorner<3, 3>() = axis_angle(j.axis, it == q.end() ? 0.0 : it->second);
    }
    t = t * origin * motion;
  }
  return t;
}

std::string baxter_urdf_path() {
  const std::string path = std::string(VQG_SHARED_DATA_DIR) + "/robots/baxter/baxter.urdf";
  return std::filesystem::exists(path) ? path : "";
}

}  // namespace vqgrasp::kinematics::testing
