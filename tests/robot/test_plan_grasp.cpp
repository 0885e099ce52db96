// robot::plan_grasp on simulated tabletop scenes with the rig's exact mapping: the true grasp is
// planned to the right place with the jaws across the box, without a depth image the fixed table
// distance lands on the same point, and every way of stopping short is a status with a reason.
// The detector-to-plan path runs with a GGCNN2 trained for a few seconds in the test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "support/scratch_folder.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/kinematics/gripper.hpp"
#include "vqgrasp/robot/grasp_depth.hpp"
#include "vqgrasp/robot/plan_grasp.hpp"
#include "vqgrasp/robot/plan_report.hpp"
#include "vqgrasp/robot/tabletop_scene.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::robot {
namespace {
namespace kin = kinematics;

// The camera's true pose as the mapping (what a perfect calibration finds).
kin::RigidMapping exact_mapping(const kin::SyntheticScene& rig) {
  kin::RigidMapping m;
  m.rotation = rig.camera_rotation;
  m.translation = rig.camera_position;
  m.yaw_offset = rig.yaw_offset();
  return m;
}

class PlanGrasp : public ::testing::Test {
 protected:
  void SetUp() override {
    setup_ = RobotSetup{kin::load_camera(kin::default_camera_file()), exact_mapping(options_.rig),
                        kin::ArmModel::load(kin::Arm::kLeft)};
    scene_ = render_tabletop_scene(setup_.camera, options_, 3, 0);
    truth_ = scene_.grasps.front();
    best_ = {grasp::DetectedGrasp{truth_.rectangle.as_grasp(), 0.9}};
  }
  GraspPlanResult plan(const cv::Mat& depth, const GraspPlanOptions& options = {}) const {
    return plan_grasp(setup_, best_, depth, options);
  }
  // A setup whose mapping moves every grasp by `shift` in base.
  RobotSetup shifted(const Eigen::Vector3d& shift) const {
    kin::RigidMapping m = exact_mapping(options_.rig);
    m.translation += shift;
    return RobotSetup{setup_.camera, m, setup_.arm};
  }

  TabletopOptions options_;
  RobotSetup setup_;
  TabletopScene scene_;
  TrueGrasp truth_;
  std::vector<grasp::DetectedGrasp> best_;
};

TEST_F(PlanGrasp, PlansTheTrueGraspWithTheJawsAcrossTheBox) {
  const GraspPlanResult r = plan(scene_.depth);
  ASSERT_EQ(r.status, PlanStatus::kPlanned) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  ASSERT_TRUE(r.grasp);
  EXPECT_EQ(r.grasp->quality, 0.9);
  EXPECT_GT(r.depth_pixels, 50);
  // The depth image's noise is 1.5 mm per pixel; the median of many is much closer.
  EXPECT_LT((r.target.pose.position - truth_.pose.position).norm(), 0.004);
  EXPECT_NEAR(r.table_z, scene_.table_z, 0.004);
  EXPECT_NEAR(r.object_height_m, truth_.object_height_m, 0.006);
  EXPECT_EQ(r.plan.frame, "left_fingertip");
  bool closed = false;
  for (const kin::Waypoint& w : r.plan.waypoints) {
    EXPECT_GE(w.pose.position.z(), scene_.table_z);
    if (w.phase != "close") continue;
    closed = true;
    const double sd = 0.2 * r.object_height_m;
    EXPECT_LT((w.pose.position - (r.target.pose.position - Eigen::Vector3d(0, 0, sd))).norm(),
              1e-4);
    EXPECT_NEAR(kin::fold_grasp_angle(kin::closing_yaw(w.pose.rotation) -
                                      kin::grasp_angle_of(truth_.pose.rotation)),
                0.0, 0.02);
  }
  EXPECT_TRUE(closed);
}

TEST_F(PlanGrasp, AFixedTableDistanceLandsOnTheSamePoint) {
  // The table's depth along the ray through the grasp centre, and the true height above it.
  const Eigen::Vector3d top_in_camera = options_.rig.camera_rotation.transpose() *
                                        (truth_.pose.position - options_.rig.camera_position);
  const Eigen::Vector3d ray = top_in_camera / top_in_camera.z();
  const Eigen::Vector3d direction = options_.rig.camera_rotation * ray;
  const double table_distance = (scene_.table_z - options_.rig.camera_position.z()) / direction.z();
  GraspPlanOptions o;
  o.table_distance_m = table_distance;
  o.object_height_m = truth_.object_height_m;
  const GraspPlanResult r = plan(cv::Mat(), o);
  ASSERT_EQ(r.status, PlanStatus::kPlanned) << r.reason;
  EXPECT_EQ(r.depth_pixels, 0);
  // The rectangle's centre is the top centre's projection: the same ray, so the same point.
  EXPECT_NEAR(r.depth_m, top_in_camera.z(), 1e-6);
  EXPECT_LT((r.target.pose.position - truth_.pose.position).norm(), 1e-6);
  EXPECT_NEAR(r.table_z, scene_.table_z, 1e-9);
  EXPECT_NEAR(r.object_height_m, truth_.object_height_m, 1e-9);
}

TEST_F(PlanGrasp, EveryWayOfStoppingShortIsAStatusWithAReason) {
  EXPECT_EQ(plan_grasp(setup_, {}, scene_.depth).status, PlanStatus::kNoGrasp);
  const GraspPlanResult weak =
      plan_grasp(setup_, {grasp::DetectedGrasp{truth_.rectangle.as_grasp(), 0.15}}, scene_.depth);
  EXPECT_EQ(weak.status, PlanStatus::kNoGrasp);
  EXPECT_NE(weak.reason.find("0.150"), std::string::npos) << weak.reason;
  EXPECT_FALSE(weak.grasp);

  const GraspPlanResult no_depth = plan(cv::Mat());
  EXPECT_EQ(no_depth.status, PlanStatus::kDepthMissing);
  EXPECT_NE(no_depth.reason.find("table distance"), std::string::npos) << no_depth.reason;
  const cv::Mat holes(scene_.depth.size(), CV_32FC1, cv::Scalar(0.0));
  const GraspPlanResult hole = plan(holes);
  EXPECT_EQ(hole.status, PlanStatus::kDepthMissing);
  EXPECT_NE(hole.reason.find("middle third"), std::string::npos) << hole.reason;
  // Depth only inside the middle third: the table cannot be found unless it is given.
  cv::Mat centre_only = holes.clone();
  for (const cv::Point& p : grasp::pixels_inside(truth_.rectangle.middle_third(), holes.size()))
    centre_only.at<float>(p) = scene_.depth.at<float>(p);
  EXPECT_EQ(plan(centre_only).status, PlanStatus::kDepthMissing);
  GraspPlanOptions known_table;
  known_table.trajectory.table_z = scene_.table_z;
  EXPECT_EQ(plan(centre_only, known_table).status, PlanStatus::kPlanned);

  GraspPlanOptions high_table;
  high_table.trajectory.table_z = truth_.pose.position.z() + 0.01;
  const GraspPlanResult below = plan(scene_.depth, high_table);
  EXPECT_EQ(below.status, PlanStatus::kBelowTable);
  EXPECT_NE(below.reason.find("nothing between the jaws"), std::string::npos) << below.reason;
  // A grasp on the bare table: its height above the table is the depth noise.
  GraspPlanOptions table_level;
  table_level.trajectory.table_z = truth_.pose.position.z() - 0.004;
  EXPECT_EQ(plan(scene_.depth, table_level).status, PlanStatus::kBelowTable);
  table_level.min_object_height_m = 0.001;
  EXPECT_EQ(plan(scene_.depth, table_level).status, PlanStatus::kPlanned);

  const GraspPlanResult far =
      plan_grasp(shifted(Eigen::Vector3d(1.5, 0.6, 0.0)), best_, scene_.depth);
  EXPECT_EQ(far.status, PlanStatus::kUnreachable);
  EXPECT_NE(far.reason.find("beyond the arm's reach"), std::string::npos) << far.reason;
  // Close to the left shoulder, on the right of the body: in reach but not within the limits.
  const Eigen::Vector3d behind(-0.25, -0.2, truth_.pose.position.z());
  const GraspPlanResult limits =
      plan_grasp(shifted(behind - truth_.pose.position), best_, scene_.depth);
  EXPECT_EQ(limits.status, PlanStatus::kJointLimits);
  EXPECT_NE(limits.reason.find("joint limits"), std::string::npos) << limits.reason;
  EXPECT_TRUE(limits.plan.waypoints.empty());

  EXPECT_STREQ(to_string(PlanStatus::kDepthMissing), "depth_missing");
  EXPECT_STREQ(to_string(PlanStatus::kJointLimits), "joint_limits");
}

TEST_F(PlanGrasp, ReportsAsJsonTextAndWaypointCsv) {
  const GraspPlanResult r = plan(scene_.depth);
  ASSERT_TRUE(r.planned()) << r.reason;
  const nlohmann::json j = nlohmann::json::parse(to_json(setup_, r));
  EXPECT_EQ(j["status"], "planned");
  EXPECT_EQ(j["reason"], "");
  EXPECT_DOUBLE_EQ(j["grasp"]["quality"].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(j["grasp"]["center"][0].get<double>(), r.grasp->grasp.centre.x);
  EXPECT_DOUBLE_EQ(j["depth_m"].get<double>(), r.depth_m);
  EXPECT_DOUBLE_EQ(j["target"]["position"][2].get<double>(), r.target.pose.position.z());
  EXPECT_EQ(j["plan"]["mapping"], "rigid");
  EXPECT_EQ(j["plan"]["frame"], "left_fingertip");
  ASSERT_EQ(j["plan"]["waypoints"].size(), r.plan.waypoints.size());
  const std::string text = to_text(r);
  EXPECT_EQ(text.rfind("image grasp 1: centre (", 0), 0u) << text;
  EXPECT_NE(text.find("median of " + std::to_string(r.depth_pixels) + " pixels"), std::string::npos)
      << text;
  EXPECT_NE(text.find("time_s phase gripper"), std::string::npos) << text;

  std::istringstream csv(waypoints_csv(setup_.arm, r.plan));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "time_s,phase,gripper,left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2,x,y,z");
  std::size_t rows = 0;
  double previous = -1.0;
  while (std::getline(csv, line)) {
    const double time = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(time, previous) << line;
    previous = time;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
    ++rows;
  }
  EXPECT_EQ(rows, r.plan.waypoints.size());

  const GraspPlanResult refused = plan(cv::Mat());
  const nlohmann::json k = nlohmann::json::parse(to_json(setup_, refused));
  EXPECT_EQ(k["status"], "depth_missing");
  EXPECT_TRUE(k["plan"].is_null());
  EXPECT_TRUE(k["target"].is_null());
  EXPECT_NE(to_text(refused).find("not planned (depth_missing): no depth image"),
            std::string::npos);
  EXPECT_EQ(waypoints_csv(setup_.arm, refused.plan).find('\n') + 1,
            waypoints_csv(setup_.arm, refused.plan).size());  // the header alone
}

TEST_F(PlanGrasp, ImagesOfAnotherSizeThanTheCameraAreRefused) {
  cv::Mat small;
  cv::resize(scene_.depth, small, cv::Size(320, 240));
  try {
    plan(small);
    FAIL() << "expected a ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

// A GGCNN2 trained for three short epochs on six synthetic images (a few seconds): its grasps go
// through plan_grasp unchanged, and the depth is the median under the chosen one.
TEST_F(PlanGrasp, DetectorToPlanWithACheckpointTrainedInTheTest) {
  const std::filesystem::path dir = testing::process_scratch_folder() / "train";
  data::write_synthetic_dataset(dir, {5, 6});
  const data::GraspDataset dataset(dir);
  train::TrainOptions t;
  t.model = "ggcnn2";
  t.grasp_epochs = 3;
  t.batch_size = 3;
  t.workers = 1;
  t.validation_share = 0;
  t.sample.crop.crop_size = 240;
  t.sample.crop.output_size = 64;
  t.grasp_learning_rate = 3e-3;
  const train::TrainingRun run = train::train_two_phase(dataset, {0, 1, 2, 3, 4, 5}, t);
  std::filesystem::remove_all(dir);
  ASSERT_LT(run.history.back().mean_loss, run.history.front().mean_loss);

  detect::DetectorOptions d;
  d.crop_size = 240;
  d.input_size = 64;
  d.peaks.threshold = -1e9;  // whatever it has learnt, its best peak is planned for
  d.peaks.min_distance = 5;
  d.peaks.max_peaks = 3;
  const detect::GraspDetector detector(std::dynamic_pointer_cast<models::GraspModel>(run.model), d);
  GraspPlanOptions o;
  o.min_quality = -1e9;
  const ImagePlan planned = plan_grasp(setup_, detector, scene_.image, scene_.depth, {}, o);
  const detect::Detection direct = detect::detect_in_window(detector, scene_.image, scene_.depth);
  ASSERT_FALSE(direct.grasps.empty());
  ASSERT_EQ(planned.detection.grasps.size(), direct.grasps.size());
  for (std::size_t i = 0; i < direct.grasps.size(); ++i) {
    EXPECT_EQ(planned.detection.grasps[i].grasp.centre, direct.grasps[i].grasp.centre);
    EXPECT_EQ(planned.detection.grasps[i].quality, direct.grasps[i].quality);
  }
  const GraspPlanResult& r = planned.result;
  ASSERT_TRUE(r.grasp);
  EXPECT_EQ(r.grasp->grasp.centre, direct.grasps[0].grasp.centre);
  EXPECT_EQ(r.grasp->grasp.angle, direct.grasps[0].grasp.angle);
  EXPECT_NE(r.status, PlanStatus::kNoGrasp);
  const std::optional<DepthReading> centre = centre_depth(scene_.depth, r.grasp->grasp);
  ASSERT_TRUE(centre);
  EXPECT_EQ(r.depth_m, centre->depth_m);
  EXPECT_THROW(plan_grasp(setup_, detector, cv::Mat(240, 320, CV_8UC3), cv::Mat()), ValueError);
}

}  // namespace
}  // namespace vqgrasp::robot
