// Baxter FK and Jacobian against an independent evaluation of the URDF chain, the committed
// table against the URDF's numbers, and the table's error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "support/scratch_folder.hpp"
#include "urdf_chain.hpp"
#include "vqgrasp/kinematics/baxter_model.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {

// Names the arm in gtest's listing of the parameterised tests.
void PrintTo(Arm arm, std::ostream* os) {
  *os << arm_name(arm);
}

namespace {

class BaxterModel : public ::testing::TestWithParam<Arm> {
 protected:
  void SetUp() override {
    if (testing::baxter_urdf_path().empty())
      GTEST_SKIP() << "the shared Baxter URDF is absent (" << VQG_SHARED_DATA_DIR << ")";
  }
  std::string side() const { return arm_name(GetParam()); }
};

std::map<std::string, double> named(const ArmModel& model, const JointVector& q) {
  std::map<std::string, double> out;
  for (int i = 0; i < 7; ++i) out[model.joint_names()[i]] = q(i);
  return out;
}

void expect_same_pose(const Pose& pose, const Eigen::Matrix4d& expected) {
  EXPECT_LT((pose.position - expected.topRightCorner<3, 1>()).norm(), 1e-6)
      << "library " << pose.position.transpose() << " vs URDF "
      << expected.topRightCorner<3, 1>().transpose();
  EXPECT_LT((pose.rotation - expected.topLeftCorner<3, 3>()).norm(), 1e-6);
}

TEST_P(BaxterModel, HandAtNeutralAndZeroMatchesTheUrdf) {
  const ArmModel model = ArmModel::load(GetParam());
  const testing::UrdfChain urdf(testing::baxter_urdf_path());
  for (const JointVector& q : {model.neutral(), JointVector::Zero().eval()})
    expect_same_pose(model.forward(q, side() + "_hand"),
                     urdf.pose_of(side() + "_hand", named(model, q)));
}

TEST_P(BaxterModel, GripperFrameIsTheUrdfEndpoint) {
  const ArmModel model = ArmModel::load(GetParam());
  const testing::UrdfChain urdf(testing::baxter_urdf_path());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q;
    for (int i = 0; i < 7; ++i)
      q(i) = std::uniform_real_distribution<double>(model.lower()(i), model.upper()(i))(rng);
    expect_same_pose(model.forward(q, side() + "_gripper"),
                     urdf.pose_of(side() + "_gripper", named(model, q)));
  }
}

TEST_P(BaxterModel, FingertipIs1577mmBeyondTheHandAlongItsZ) {
  const ArmModel model = ArmModel::load(GetParam());
  const JointVector q = model.neutral();
  const Pose hand = model.forward(q, side() + "_hand");
  const Pose tip = model.forward(q, side() + "_fingertip");
  EXPECT_LT((tip.position - (hand.position + 0.1577 * hand.rotation.col(2))).norm(), 1e-12);
}

TEST_P(BaxterModel, TableRepeatsTheUrdfJoints) {
  const ArmModel model = ArmModel::load(GetParam());
  const testing::UrdfChain urdf(testing::baxter_urdf_path());
  int revolute = 0;
  for (const testing::UrdfJoint& j : urdf.chain_to(side() + "_hand")) {
    if (j.type != "revolute") continue;
    ASSERT_LT(revolute, 7);
    EXPECT_EQ(model.joint_names()[revolute], j.name);
    EXPECT_DOUBLE_EQ(model.lower()(revolute), j.lower) << j.name;
    EXPECT_DOUBLE_EQ(model.upper()(revolute), j.upper) << j.name;
    EXPECT_DOUBLE_EQ(model.max_velocity()(revolute), j.velocity) << j.name;
    ++revolute;
  }
  EXPECT_EQ(revolute, 7);
}

TEST_P(BaxterModel, JacobianMatchesFiniteDifferences) {
  const ArmModel model = ArmModel::load(GetParam());
  const std::string frame = model.default_frame();
  JointVector q;
  q << 0.3, -0.4, 0.2, 1.1, -0.5, 0.9, 0.4;
  const ArmJacobian j = model.jacobian(q, frame);
  const double h = 1e-6;
  for (int i = 0; i < 7; ++i) {
    JointVector plus = q, minus = q;
    plus(i) += h;
    minus(i) -= h;
    const Pose a = model.forward(plus, frame), b = model.forward(minus, frame);
    const Eigen::Vector3d linear = (a.position - b.position) / (2 * h);
    const Eigen::AngleAxisd turn(a.rotation * b.rotation.transpose());
    const Eigen::Vector3d angular = turn.angle() * turn.axis() / (2 * h);
    EXPECT_LT((j.block<3, 1>(0, i) - linear).norm(), 1e-6) << "joint " << i;
    EXPECT_LT((j.block<3, 1>(3, i) - angular).norm(), 1e-6) << "joint " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, BaxterModel, ::testing::Values(Arm::kLeft, Arm::kRight),
                         [](const auto& info) { return std::string(arm_name(info.param)); });

TEST(BaxterModelErrors, UnknownFrameListsTheKnownOnes) {
  const ArmModel model = ArmModel::load(Arm::kLeft);
  try {
    model.forward(model.neutral(), "left_elbow_camera");
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("left_fingertip"), std::string::npos) << e.what();
  }
}

TEST(BaxterModelErrors, MalformedTableNamesFileAndLine) {
  const std::string path = (vqgrasp::testing::process_scratch_folder() / "bad_arms.csv").string();
  std::ifstream in(default_arm_table());
  std::ofstream out(path);
  std::string line;
  int n = 0, bad_line = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.rfind("left,left_e1,", 0) == 0) {
      line.replace(line.find("0.26242"), 7, "0.26x42");
      bad_line = n;
    }
    out << line << "\n";
  }
  out.close();
  ASSERT_GT(bad_line, 0);
  try {
    ArmModel::load(Arm::kLeft, path);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), bad_line) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad_arms.csv:" + std::to_string(bad_line)),
              std::string::npos)
        << e.what();
  }
}

TEST(BaxterModelErrors, ParseArm) {
  EXPECT_EQ(parse_arm("right"), Arm::kRight);
  EXPECT_THROW(parse_arm("middle"), ValueError);
}

}  // namespace
}  // namespace vqgrasp::kinematics
