// baxter_kinematics: forward kinematics (joints -> pose), inverse kinematics (pose -> joints) and
// the safe grasp plan (pixel grasp -> joint waypoints) of Baxter's arms, as text or one JSON
// object on stdout.
#include <iostream>
#include <optional>

#include "tool_app.hpp"
#include "vqgrasp/kinematics/arm_report.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace {
namespace kin = vqgrasp::kinematics;
using vqgrasp::tools::parse_number_list;

struct Common {
  std::string arm = "left";
  std::string frame;  // default: the arm's _gripper
  bool json = false;
};

void add_common(CLI::App* command, Common& common) {
  command->add_option("--arm", common.arm, "left or right")
      ->check(CLI::IsMember({"left", "right"}));
  command->add_option("--frame", common.frame,
                      "tool frame: <arm>_hand, <arm>_gripper (default) or <arm>_fingertip");
  command->add_flag("--json", common.json, "print one JSON object");
}

kin::JointVector joints_from(const std::string& text, const std::string& option) {
  const std::vector<double> v = parse_number_list(text, option, 7);
  return Eigen::Map<const kin::JointVector>(v.data());
}

std::string frame_or_default(const kin::ArmModel& model, const std::string& frame) {
  return frame.empty() ? model.default_frame() : frame;
}

int run_fk(const Common& common, const std::string& joints_text) {
  const kin::ArmModel model = kin::ArmModel::load(kin::parse_arm(common.arm));
  const kin::JointVector q = joints_from(joints_text, "--joints");
  const std::string frame = frame_or_default(model, common.frame);
  if (!model.within_limits(q))
    std::cerr << "baxter_kinematics: warning: joints outside the URDF limits\n";
  const kin::Pose pose = model.forward(q, frame);
  std::cout << (common.json ? kin::fk_json(model, frame, q, pose) + "\n"
                            : kin::fk_text(frame, pose));
  return 0;
}

int run_ik(const Common& common, const std::string& position_text,
           const std::string& quaternion_text, const std::string& seed_text) {
  const kin::ArmModel model = kin::ArmModel::load(kin::parse_arm(common.arm));
  const std::string frame = frame_or_default(model, common.frame);
  const std::vector<double> p = parse_number_list(position_text, "--position", 3);
  const std::vector<double> q = parse_number_list(quaternion_text, "--quaternion", 4);
  std::optional<kin::JointVector> seed;
  if (!seed_text.empty()) seed = joints_from(seed_text, "--seed");
  kin::Quaternion quaternion{q[0], q[1], q[2], q[3]};
  try {
    quaternion = kin::canonical(quaternion);
  } catch (const vqgrasp::ValueError& e) {
    throw vqgrasp::UsageError(std::string("--quaternion: ") + e.what());
  }
  const kin::Pose target = kin::make_pose(Eigen::Vector3d(p[0], p[1], p[2]), quaternion);
  const kin::JointVector joints = kin::solve_ik_or_throw(model, target, frame, seed);
  const kin::IkReport report = kin::ik_report(model, target, frame, joints);
  std::cout << (common.json ? kin::ik_json(model, frame, report) + "\n"
                            : kin::ik_text(model, report));
  return 0;
}

struct PlanArgs {
  std::string pixel, camera, mapping;
  double angle = 0.0, opening = 0.0, depth = 0.0, object_height = 0.0;
  std::optional<double> table_z;
  kin::PlanOptions options;
};

int run_plan(const Common& common, PlanArgs& args) {
  const kin::ArmModel model = kin::ArmModel::load(kin::parse_arm(common.arm));
  const std::vector<double> pixel = parse_number_list(args.pixel, "--pixel", 2);
  const kin::CameraModel camera =
      kin::load_camera(args.camera.empty() ? kin::default_camera_file() : args.camera);
  const kin::GraspMapping mapping = kin::load_mapping(args.mapping);
  const kin::PixelGrasp pixel_grasp{pixel[0], pixel[1], args.angle, args.opening, args.depth};
  const kin::RobotGrasp grasp = kin::robot_grasp(camera, mapping, pixel_grasp);
  args.options.table_z = args.table_z;
  args.options.frame = common.frame;
  const kin::GraspPlan plan = kin::plan_grasp(model, grasp.pose, args.object_height, args.options);
  std::cout << (common.json ? kin::plan_json(model, kin::mapping_kind(mapping), grasp, plan) + "\n"
                            : kin::plan_text(grasp, plan));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Baxter arm kinematics: fk, ik and the safe grasp plan", "baxter_kinematics"};
  app.require_subcommand(1);

  Common fk_common, ik_common, plan_common;
  std::string joints, position, quaternion, seed;
  CLI::App* fk = app.add_subcommand("fk", "joints -> pose of a tool frame in base");
  add_common(fk, fk_common);
  fk->add_option("--joints", joints, "s0,s1,e0,e1,w0,w1,w2 in radians")->required();

  CLI::App* ik = app.add_subcommand("ik", "pose in base -> joints within the limits");
  add_common(ik, ik_common);
  ik->add_option("--position", position, "x,y,z in metres")->required();
  ik->add_option("--quaternion", quaternion, "qx,qy,qz,qw")->required();
  ik->add_option("--seed", seed, "s0,...,w2 to stay near (default: neutral first)");

  PlanArgs plan_args;
  CLI::App* plan = app.add_subcommand("plan", "pixel grasp -> joint waypoints of the safe grasp");
  add_common(plan, plan_common);
  plan->add_option("--pixel", plan_args.pixel, "u,v grasp centre in pixels of the camera image")
      ->required();
  plan->add_option("--angle", plan_args.angle, "grasp angle in radians (GGCNN)")->required();
  plan->add_option("--opening", plan_args.opening, "gripper opening in pixels")->required();
  plan->add_option("--depth", plan_args.depth, "depth at the grasp centre in metres")->required();
  plan->add_option("--object-height", plan_args.object_height, "object height in metres")
      ->required();
  plan->add_option("--camera", plan_args.camera, "camera YAML (default: the shipped D435)");
  plan->add_option("--mapping", plan_args.mapping, "mapping YAML from calibrate_mapping")
      ->required();
  plan->add_option("--table-z", plan_args.table_z,
                   "table height in base (default: grasp z - object height)");
  plan->add_option("--safe-height", plan_args.options.safe_height_m, "T above the table (0.20)");
  plan->add_option("--depth-fraction", plan_args.options.depth_fraction,
                   "sd as a fraction of the object height (0.20)");
  plan->add_option("--rate", plan_args.options.rate_hz, "samples per second (10)");

  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    if (fk->parsed()) return run_fk(fk_common, joints);
    if (ik->parsed()) return run_ik(ik_common, position, quaternion, seed);
    return run_plan(plan_common, plan_args);
  });
}
