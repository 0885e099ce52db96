// Placing boxes on the simulated table and ray-casting the camera's colour and depth images.
#include "vqgrasp/robot/tabletop_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::robot {
namespace {

// Uniform and normal numbers from the raw 64-bit engine (the standard distributions differ
// between standard libraries; these do not).
class Random {
 public:
  Random(std::uint64_t seed, int index) {
    std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                           static_cast<std::uint32_t>(index), 0x7ab1e7u};
    engine_.seed(sequence);
  }
  double uniform(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  double normal() {
    const double u = uniform(1e-300, 1.0), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * kPi * v);
  }

 private:
  std::mt19937_64 engine_;
};

Eigen::Vector3d in_camera(const kinematics::SyntheticScene& rig, const Eigen::Vector3d& base) {
  return rig.camera_rotation.transpose() * (base - rig.camera_position);
}

cv::Point2d project(const kinematics::CameraModel& camera, const kinematics::SyntheticScene& rig,
                    const Eigen::Vector3d& base) {
  const Eigen::Vector2d p = kinematics::camera_to_pixel(camera, in_camera(rig, base));
  return {p.x(), p.y()};
}

Eigen::Vector3d horizontal(double yaw) {
  return {std::cos(yaw), std::sin(yaw), 0.0};
}

TrueGrasp true_grasp(const kinematics::CameraModel& camera, const TabletopOptions& o,
                     const TabletopObject& box) {
  TrueGrasp g;
  const double closing = box.yaw + kPi / 2;  // across the width
  const Eigen::Vector3d top(box.x, box.y, o.rig.table_z + box.height_m);
  g.pose = {top, kinematics::grasp_rotation(closing)};
  g.object_height_m = box.height_m;
  g.opening_m = box.width_m + o.grasp_margin_m;
  const cv::Point2d a = project(camera, o.rig, top - g.opening_m / 2 * horizontal(closing));
  const cv::Point2d b = project(camera, o.rig, top + g.opening_m / 2 * horizontal(closing));
  const cv::Point2d c = project(camera, o.rig, top - o.jaw_m / 2 * horizontal(box.yaw));
  const cv::Point2d d = project(camera, o.rig, top + o.jaw_m / 2 * horizontal(box.yaw));
  const cv::Point2d across = b - a;
  g.rectangle =
      grasp::Grasp{project(camera, o.rig, top), grasp::fold_angle(std::atan2(-across.y, across.x)),
                   cv::norm(across), cv::norm(d - c)}
          .as_rectangle();
  return g;
}

void check_options(const kinematics::CameraModel& camera, const TabletopOptions& o) {
  if (o.min_objects < 1 || o.max_objects < o.min_objects)
    throw ValueError("tabletop scene: needs 1 <= min_objects <= max_objects");
  if (!(o.min_length_m > 0 && o.max_length_m >= o.min_length_m && o.min_width_m > 0 &&
        o.max_width_m >= o.min_width_m && o.min_height_m > 0 &&
        o.rig.max_object_height >= o.min_height_m && o.grasp_margin_m >= 0 && o.jaw_m > 0))
    throw ValueError("tabletop scene: object sizes must be positive ranges");
  if (o.window_px <= 2 * o.border_px || o.window_px > std::min(camera.width, camera.height))
    throw ValueError("tabletop scene: a window of " + std::to_string(o.window_px) +
                     " px does not fit the " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height) + " image");
}

bool inside_window(const kinematics::CameraModel& camera, const TabletopOptions& o,
                   const grasp::GraspRectangle& r) {
  const double half = o.window_px / 2.0 - o.border_px;
  const cv::Point2d centre((camera.width - 1) / 2.0, (camera.height - 1) / 2.0);
  for (const cv::Point2d& p : r.corners())
    if (std::abs(p.x - centre.x) > half || std::abs(p.y - centre.y) > half) return false;
  return true;
}

// Ray (origin, direction) against a box: the entering distance and the face's normal (base).
bool hit_box(const TabletopObject& box, double table_z, const Eigen::Vector3d& origin,
             const Eigen::Vector3d& direction, double& t, Eigen::Vector3d& normal) {
  const Eigen::Matrix3d to_local =
      Eigen::AngleAxisd(-box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre(box.x, box.y, table_z + box.height_m / 2);
  const Eigen::Vector3d p = to_local * (origin - centre), d = to_local * direction;
  const Eigen::Vector3d half(box.length_m / 2, box.width_m / 2, box.height_m / 2);
  double near = -std::numeric_limits<double>::infinity(), far = -near;
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d(k)) < 1e-12) {
      if (std::abs(p(k)) > half(k)) return false;
      continue;
    }
    double t0 = (-half(k) - p(k)) / d(k), t1 = (half(k) - p(k)) / d(k);
    const double entering_sign = t0 < t1 ? -1.0 : 1.0;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > near) {
      near = t0;
      axis = k;
      sign = entering_sign;
    }
    far = std::min(far, t1);
  }
  if (axis < 0 || near > far || near <= 0) return false;
  Eigen::Vector3d local_normal = Eigen::Vector3d::Zero();
  local_normal(axis) = sign;
  normal = to_local.transpose() * local_normal;
  t = near;
  return true;
}

cv::Vec3d object_colour(Random& random) {
  cv::Mat hsv(
      1, 1, CV_8UC3,
      cv::Scalar(random.uniform(0, 180), random.uniform(120, 255), random.uniform(70, 200)));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

}  // namespace

std::vector<grasp::GraspRectangle> true_rectangles(const TabletopScene& scene) {
  std::vector<grasp::GraspRectangle> out;
  for (const TrueGrasp& g : scene.grasps) out.push_back(g.rectangle);
  return out;
}

TabletopScene render_tabletop_scene(const kinematics::CameraModel& camera, const TabletopOptions& o,
                                    std::uint64_t seed, int index) {
  check_options(camera, o);
  Random random(seed, index);
  TabletopScene scene;
  scene.table_z = o.rig.table_z;
  const int wanted =
      o.min_objects + static_cast<int>(random.uniform() * (o.max_objects - o.min_objects + 1));
  for (int attempt = 0; attempt < 400 && static_cast<int>(scene.objects.size()) < wanted;
       ++attempt) {
    TabletopObject box;
    box.x = random.uniform(o.rig.x_min, o.rig.x_max);
    box.y = random.uniform(o.rig.y_min, o.rig.y_max);
    box.yaw = random.uniform(-kPi, kPi);
    box.length_m = random.uniform(o.min_length_m, o.max_length_m);
    box.width_m = random.uniform(o.min_width_m, std::min(o.max_width_m, 0.7 * box.length_m));
    box.height_m = random.uniform(o.min_height_m, o.rig.max_object_height);
    const double radius = std::hypot(box.length_m, box.width_m) / 2;
    bool free = true;
    for (const TabletopObject& other : scene.objects)
      free = free && std::hypot(other.x - box.x, other.y - box.y) >
                         radius + std::hypot(other.length_m, other.width_m) / 2 + 0.03;
    if (!free) continue;
    const TrueGrasp grasp = true_grasp(camera, o, box);
    if (!inside_window(camera, o, grasp.rectangle)) continue;
    scene.objects.push_back(box);
    scene.grasps.push_back(grasp);
  }
  if (scene.objects.empty())
    throw ValueError("tabletop scene " + std::to_string(index) +
                     ": no box fits with its grasp inside the detector's window");

  std::vector<cv::Vec3d> colours;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) colours.push_back(object_colour(random));
  // The table: a light grey with soft blotches (a low-resolution noise field, enlarged).
  cv::Mat blotches(12, 16, CV_64FC1);
  for (int y = 0; y < blotches.rows; ++y)
    for (int x = 0; x < blotches.cols; ++x) blotches.at<double>(y, x) = 8 * random.normal();
  cv::resize(blotches, blotches, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_CUBIC);
  const double grey = random.uniform(175, 215);
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.4, 1.0).normalized();

  scene.image.create(camera.height, camera.width, CV_8UC3);
  scene.depth.create(camera.height, camera.width, CV_32FC1);
  const Eigen::Vector3d origin = o.rig.camera_position;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      // Along the ray through the pixel, the parameter of camera z = 1 is the depth itself.
      const Eigen::Vector3d direction =
          o.rig.camera_rotation * kinematics::pixel_to_camera(camera, u, v, 1.0);
      double depth = (o.rig.table_z - origin.z()) / direction.z();
      cv::Vec3d colour(grey + blotches.at<double>(v, u), grey + blotches.at<double>(v, u),
                       grey + 4 + blotches.at<double>(v, u));
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        double t = 0.0;
        Eigen::Vector3d normal;
        if (hit_box(scene.objects[i], o.rig.table_z, origin, direction, t, normal) && t < depth) {
          depth = t;
          colour = colours[i] * (0.55 + 0.45 * std::max(0.0, normal.dot(light)));
        }
      }
      if (!(depth > 0.0)) depth = 0.0;  // a ray that never meets the table
      scene.depth.at<float>(v, u) = static_cast<float>(depth);
      scene.image.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<unsigned char>(colour[0]),
                                                  cv::saturate_cast<unsigned char>(colour[1]),
                                                  cv::saturate_cast<unsigned char>(colour[2]));
    }
  cv::GaussianBlur(scene.image, scene.image, cv::Size(0, 0), 0.7);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      float& d = scene.depth.at<float>(v, u);
      if (random.uniform() < o.depth_dropout)
        d = 0.0f;
      else if (d > 0.0f)
        d += static_cast<float>(o.depth_noise_m * random.normal());
    }
  return scene;
}

}  // namespace vqgrasp::robot
