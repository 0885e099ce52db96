// Rendering of one synthetic scene and the search for its positive and negative grasps.
#include "vqgrasp/data/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "seeds.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {
const cv::Size kSize(640, 480);
constexpr double kMaxOpening = 140.0;      // the widest the simulated gripper opens, pixels
constexpr int kShift = 4;                  // sub-pixel bits of OpenCV's drawing functions
constexpr std::size_t kMaxPositives = 16;  // a crowded scene keeps a random 16 of its tiles

// A piece of an object. bar: `length` along `angle`, `width` across; disk: diameter `length`;
// ring: outer diameter `length`, wall `width` (a mug's body, open inside).
struct Part {
  enum class Kind { kBar, kDisk, kRing } kind;
  cv::Point2d centre;
  double angle = 0.0;
  double length = 0.0;
  double width = 0.0;
  cv::Scalar colour;    // B, G, R in [0, 255]
  double height = 0.0;  // metres above the board
};

struct Object {
  std::string kind;
  std::vector<Part> parts;
};

double uniform(Generator& g, double lo, double hi) {
  return lo + (hi - lo) * g.uniform_double();
}

cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))),
          static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

cv::Scalar random_colour(Generator& g) {
  // A saturated hue over a mid-to-dark value, so objects stand out from the light board.
  cv::Mat hsv(1, 1, CV_8UC3,
              cv::Scalar(uniform(g, 0, 180), uniform(g, 120, 255), uniform(g, 60, 200)));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

Part bar(cv::Point2d centre, double angle, double length, double width, cv::Scalar colour,
         double height) {
  return {Part::Kind::kBar, centre, angle, length, width, colour, height};
}

// The main object of an object id, in its own frame (centred near the origin, angle 0).
Object make_object(std::uint64_t seed, int object_id) {
  Generator g(detail::stream_seed(seed, 1000000 + static_cast<std::uint64_t>(object_id)));
  static const char* kinds[] = {"box", "cylinder", "l_shape", "t_shape", "mug", "tool"};
  Object o{kinds[g.uniform_int(6)], {}};
  const cv::Scalar colour = random_colour(g);
  const double height = uniform(g, 0.03, 0.10);
  if (o.kind == "box") {
    const double length = uniform(g, 60, 150);
    o.parts.push_back(
        bar({0, 0}, 0, length, uniform(g, 28, std::min(75.0, 0.8 * length)), colour, height));
  } else if (o.kind == "cylinder") {
    o.parts.push_back({Part::Kind::kDisk, {0, 0}, 0, uniform(g, 36, 118), 0, colour, height});
  } else if (o.kind == "l_shape") {
    const double w = uniform(g, 22, 40), a = uniform(g, 70, 130), b = uniform(g, 50, 100);
    o.parts.push_back(bar({0, 0}, 0, a, w, colour, height));
    o.parts.push_back(bar({a / 2 - w / 2, (b - w) / 2}, kPi / 2, b, w, colour, height));
  } else if (o.kind == "t_shape") {
    const double w = uniform(g, 22, 40), a = uniform(g, 80, 140), b = uniform(g, 50, 100);
    o.parts.push_back(bar({0, 0}, 0, a, w, colour, height));
    o.parts.push_back(bar({0, (w + b) / 2}, kPi / 2, b, w, colour, height));
  } else if (o.kind == "mug") {
    const double d = uniform(g, 60, 100), wall = uniform(g, 6, 10), handle = uniform(g, 24, 34);
    o.parts.push_back(
        bar({d / 2 + handle / 2 - 3, 0}, 0, handle, uniform(g, 9, 14), colour, height * 0.8));
    o.parts.push_back({Part::Kind::kRing, {0, 0}, 0, d, wall, colour, height});
  } else {  // a hammer or a screwdriver: a handle and a grey metal head or shaft
    const double length = uniform(g, 90, 150), w = uniform(g, 14, 24);
    const cv::Scalar metal = cv::Scalar::all(uniform(g, 90, 150));
    o.parts.push_back(bar({0, 0}, 0, length, w, colour, 0.03));
    if (g.uniform_int(2) == 0) {
      const double head = uniform(g, 16, 26);
      o.parts.push_back(
          bar({length / 2 + head / 2, 0}, kPi / 2, uniform(g, 45, 75), head, metal, 0.035));
    } else {
      const double shaft = uniform(g, 40, 80);
      o.parts.push_back(bar({length / 2 + shaft / 2, 0}, 0, shaft, uniform(g, 5, 8), metal, 0.02));
    }
  }
  return o;
}

// The object turned by `angle` (counter-clockwise on screen) and moved to `centre`.
Object posed(Object o, cv::Point2d centre, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Part& p : o.parts) {
    p.centre =
        centre + cv::Point2d(c * p.centre.x + s * p.centre.y, -s * p.centre.x + c * p.centre.y);
    p.angle += angle;
  }
  return o;
}

double radius(const Object& o) {
  double r = 0;
  for (const Part& p : o.parts)
    r = std::max(r, cv::norm(p.centre) + std::hypot(p.length, p.width) / 2);
  return r;
}

// Draws the part's footprint (for a ring: its wall) into `target` with `value`.
void draw_part(cv::Mat& target, const Part& p, const cv::Scalar& value) {
  if (p.kind == Part::Kind::kBar) {
    const grasp::GraspRectangle r =
        grasp::Grasp{p.centre, p.angle, p.length, p.width}.as_rectangle();
    std::vector<cv::Point> poly;
    for (const cv::Point2d& c : r.corners()) poly.push_back(fixed(c));
    cv::fillConvexPoly(target, poly, value, cv::LINE_8, kShift);
  } else if (p.kind == Part::Kind::kDisk) {
    cv::circle(target, fixed(p.centre), static_cast<int>(std::lround(p.length / 2 * (1 << kShift))),
               value, cv::FILLED, cv::LINE_8, kShift);
  } else {
    cv::circle(target, fixed(p.centre),
               static_cast<int>(std::lround((p.length - p.width) / 2 * (1 << kShift))), value,
               std::max(1, static_cast<int>(std::lround(p.width))), cv::LINE_8, kShift);
  }
}

// The inside of a ring (a mug's floor), drawn after the wall.
void draw_inside(cv::Mat& target, const Part& p, const cv::Scalar& value) {
  if (p.kind != Part::Kind::kRing) return;
  cv::circle(target, fixed(p.centre),
             static_cast<int>(std::lround((p.length / 2 - p.width) * (1 << kShift))), value,
             cv::FILLED, cv::LINE_8, kShift);
}

bool on_mask(const cv::Mat& mask, const cv::Point2d& p) {
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<unsigned char>(y, x) != 0;
}

bool inside_image(const grasp::GraspRectangle& r) {
  const cv::Rect2d b = r.bounding_box();
  return b.x >= 2 && b.y >= 2 && b.x + b.width <= kSize.width - 3 &&
         b.y + b.height <= kSize.height - 3;
}

// A parallel gripper at r closes along its first edge: it can hold what lies between its fingers
// when both fingers (the jaw edges 1-2 and 3-0) come down on free board.
bool can_grasp(const cv::Mat& mask, const grasp::GraspRectangle& r) {
  if (r.opening() > kMaxOpening) return false;
  constexpr int kSteps = 12;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = static_cast<double>(i) / kSteps;
    if (on_mask(mask, r.corner(1) + t * (r.corner(2) - r.corner(1))) ||
        on_mask(mask, r.corner(3) + t * (r.corner(0) - r.corner(3))))
      return false;
  }
  const cv::Point2d a = (r.corner(3) + r.corner(0)) * 0.5, b = (r.corner(1) + r.corner(2)) * 0.5;
  for (int i = 1; i < 4 * kSteps; ++i)
    if (on_mask(mask, a + (static_cast<double>(i) / (4 * kSteps)) * (b - a))) return true;
  return false;
}

// Candidate grasps on a part: `good` ones across it, `bad` ones that should fail (along the long
// axis of a bar, across a disk too wide for the gripper). The good ones cover all of the part a
// gripper can take, as a careful labeller marks it: a bar's length tiled a jaw apart (at most
// kTilesPerBar), a disk at three angles 60 degrees apart (each jittered by up to 8), a rim at six
// places around it. So a detector that picks any graspable place is scored right, not only one near
// where a label fell.
constexpr int kTilesPerBar = 8;

void candidates(const Part& p, Generator& g, std::vector<grasp::Grasp>& good,
                std::vector<grasp::Grasp>& bad) {
  const double jaw = uniform(g, 14, 32);
  const auto jitter = [&] { return uniform(g, -0.14, 0.14); };
  const cv::Point2d axis(std::cos(p.angle), -std::sin(p.angle));
  if (p.kind == Part::Kind::kBar) {
    const double reach = std::max(0.0, p.length / 2 - jaw / 2 - 2);
    const int tiles = std::min(kTilesPerBar, 1 + static_cast<int>(2 * reach / jaw));
    const double spacing = tiles > 1 ? std::min(jaw, 2 * reach / (tiles - 1)) : 0.0;
    const double slack = 2 * reach - (tiles - 1) * spacing;
    const double first = -(tiles - 1) * spacing / 2 + uniform(g, -slack / 2, slack / 2);
    for (int i = 0; i < tiles; ++i)
      good.push_back({p.centre + (first + i * spacing) * axis, p.angle + kPi / 2 + jitter(),
                      p.width + uniform(g, 14, 26), jaw});
    if (p.length > 1.6 * p.width)  // closing along the long axis: the fingers land on the box
      bad.push_back({p.centre, p.angle + jitter(), p.length * uniform(g, 0.5, 0.85), jaw});
    // Across, but narrower than the part: too wide for this opening.
    bad.push_back({p.centre + uniform(g, -reach, reach) * axis, p.angle + kPi / 2 + jitter(),
                   p.width * uniform(g, 0.4, 0.8), jaw});
  } else if (p.kind == Part::Kind::kDisk) {
    const double opening = p.length + uniform(g, 14, 26);
    const double first = uniform(g, -kPi / 2, -kPi / 6);
    for (int i = 0; i < 3; ++i) {
      const double a = first + i * kPi / 3 + jitter();
      (opening <= kMaxOpening ? good : bad)
          .push_back({p.centre, a,
                      opening <= kMaxOpening ? opening : uniform(g, 0.6, 0.9) * p.length, jaw});
    }
  } else {
    const double first = uniform(g, -kPi, kPi);
    for (int i = 0; i < 6; ++i) {  // across the wall of the rim, radially
      const double phi = first + i * kPi / 3 + jitter();
      const cv::Point2d dir(std::cos(phi), -std::sin(phi));
      good.push_back({p.centre + (p.length - p.width) / 2 * dir, phi + jitter(),
                      p.width + uniform(g, 12, 18), jaw});
    }
    bad.push_back({p.centre, uniform(g, -kPi / 2, kPi / 2), p.length * uniform(g, 0.45, 0.7), jaw});
  }
}

// The board's texture, added to every channel: low-frequency blotches and fine grain.
cv::Mat texture(Generator& g, cv::RNG& noise) {
  cv::Mat blotches(12, 16, CV_32FC1), grain(kSize, CV_32FC1);
  noise.fill(blotches, cv::RNG::NORMAL, 0, uniform(g, 2, 5));
  cv::resize(blotches, blotches, kSize, 0, 0, cv::INTER_CUBIC);
  noise.fill(grain, cv::RNG::NORMAL, 0, uniform(g, 1.5, 4));
  return blotches + grain;
}

// Light as a gain per pixel: a global level, a gradient in a random direction and a soft spot.
cv::Mat lighting(Generator& g) {
  const double level = uniform(g, 0.78, 1.08), slope = uniform(g, -0.18, 0.18),
               dir = uniform(g, -kPi, kPi);
  const double spot = uniform(g, 0.0, 0.2), sigma = uniform(g, 120, 300);
  const cv::Point2d centre(uniform(g, 0, kSize.width), uniform(g, 0, kSize.height));
  const double cx = std::cos(dir) / 400.0, cy = std::sin(dir) / 400.0;
  std::vector<double> spot_x(static_cast<std::size_t>(kSize.width));  // the spot is separable
  for (int x = 0; x < kSize.width; ++x)
    spot_x[static_cast<std::size_t>(x)] =
        std::exp(-(x - centre.x) * (x - centre.x) / (2 * sigma * sigma));
  cv::Mat light(kSize, CV_32FC1);
  for (int y = 0; y < kSize.height; ++y) {
    float* row = light.ptr<float>(y);
    const double spot_y = spot * std::exp(-(y - centre.y) * (y - centre.y) / (2 * sigma * sigma));
    for (int x = 0; x < kSize.width; ++x)
      row[x] = static_cast<float>(level + slope * ((x - 320) * cx + (y - 240) * cy) +
                                  spot_y * spot_x[static_cast<std::size_t>(x)]);
  }
  return light;
}

// Places the main object and 0-2 companions without overlap; empty when they do not fit.
std::vector<Object> arrange(std::uint64_t seed, int index, Generator& g) {
  std::vector<Object> objects;
  const int companions = g.uniform_int(3) == 0 ? static_cast<int>(1 + g.uniform_int(2)) : 0;
  for (int k = 0; k <= companions; ++k) {
    const Object shape =
        k == 0 ? make_object(seed, index / kSyntheticImagesPerObject)
               : make_object(seed ^ 0x5bd1e995ULL, static_cast<int>(g.uniform_int(1 << 20)));
    const double r = radius(shape);
    for (int attempt = 0; attempt < 30; ++attempt) {
      const cv::Point2d c = k == 0 ? cv::Point2d(uniform(g, 250, 390), uniform(g, 180, 300))
                                   : cv::Point2d(uniform(g, 90, 550), uniform(g, 80, 400));
      bool fits =
          c.x - r > 10 && c.y - r > 10 && c.x + r < kSize.width - 10 && c.y + r < kSize.height - 10;
      for (const Object& o : objects)
        fits = fits && cv::norm(o.parts[0].centre - c) > r + radius(o) + 15;
      if (!fits) continue;
      objects.push_back(posed(shape, c, uniform(g, -kPi, kPi)));
      break;
    }
    if (objects.empty()) return objects;  // the main object did not fit: try another pose
  }
  return objects;
}
}  // namespace

SyntheticScene render_synthetic_scene(std::uint64_t seed, int index) {
  Generator g(detail::stream_seed(seed, static_cast<std::uint64_t>(index)));
  SyntheticScene scene;
  scene.object_id = index / kSyntheticImagesPerObject;
  std::vector<Object> objects;
  cv::Mat mask;  // where the objects stand (a ring's inside is free)
  // A new arrangement until the main object fits and some grasp is possible (almost always the
  // first; a companion can crowd every grasp out).
  while (scene.positives.empty()) {
    objects = arrange(seed, index, g);
    if (objects.empty()) continue;
    mask = cv::Mat::zeros(kSize, CV_8UC1);
    for (const Object& o : objects)
      for (const Part& p : o.parts) draw_part(mask, p, cv::Scalar(255));
    std::vector<grasp::Grasp> good, bad, off;
    for (const Object& o : objects)
      for (const Part& p : o.parts) candidates(p, g, good, bad);
    for (int i = 0; i < 6; ++i)
      off.push_back({{uniform(g, 60, 580), uniform(g, 60, 420)},
                     uniform(g, -kPi / 2, kPi / 2),
                     uniform(g, 30, 80),
                     uniform(g, 14, 32)});
    g.shuffle(good);
    g.shuffle(bad);
    for (const grasp::Grasp& c : good) {
      const grasp::GraspRectangle r = c.as_rectangle();
      if (scene.positives.size() < kMaxPositives && inside_image(r) && can_grasp(mask, r))
        scene.positives.push_back(r);
    }
    // Negatives on the objects first (too wide, along a long axis), then off them.
    bad.insert(bad.end(), off.begin(), off.end());
    const std::size_t negatives = 2 + g.uniform_int(3);
    scene.negatives.clear();
    for (const grasp::Grasp& c : bad) {
      const grasp::GraspRectangle r = c.as_rectangle();
      if (scene.negatives.size() < negatives && inside_image(r) && !can_grasp(mask, r))
        scene.negatives.push_back(r);
    }
  }
  scene.object_kind = objects.front().kind;

  cv::RNG noise(detail::stream_seed(seed ^ 0xa5a5a5a5ULL, static_cast<std::uint64_t>(index)));
  const double grey = uniform(g, 190, 232);
  cv::Mat colour(kSize, CV_8UC3,
                 cv::Scalar(grey + uniform(g, -12, 12), grey + uniform(g, -12, 12),
                            grey + uniform(g, -12, 12)));
  const double board_depth = uniform(g, 0.62, 0.72), tilt_x = uniform(g, -4e-5, 4e-5),
               tilt_y = uniform(g, -4e-5, 4e-5);
  cv::Mat depth(kSize, CV_32FC1);
  for (int y = 0; y < kSize.height; ++y) {
    float* row = depth.ptr<float>(y);
    for (int x = 0; x < kSize.width; ++x)
      row[x] = static_cast<float>(board_depth + tilt_x * (x - 320) + tilt_y * (y - 240));
  }
  for (const Object& o : objects)
    for (const Part& p : o.parts) {
      draw_part(colour, p, p.colour * 0.6);  // a darker rim, then the face inset
      Part face = p;
      face.length = p.kind == Part::Kind::kRing ? p.length - 1 : std::max(1.0, p.length - 3);
      face.width = p.kind == Part::Kind::kRing ? p.width - 2 : std::max(1.0, p.width - 3);
      draw_part(colour, face, p.colour * uniform(g, 0.95, 1.1));
      draw_inside(colour, p, p.colour * 0.45);
      draw_part(depth, p, cv::Scalar(board_depth - p.height));
      draw_inside(depth, p, cv::Scalar(board_depth - 0.01));
    }

  // Shadows fall on the board beside each object, softened; the light multiplies everything.
  cv::Mat shadow = cv::Mat::zeros(kSize, CV_32FC1);
  const cv::Point2d offset(uniform(g, -10, 10), uniform(g, 2, 12));
  for (const Object& o : objects)
    for (Part p : o.parts) {
      p.centre += offset;
      draw_part(shadow, p, cv::Scalar(1));
    }
  cv::GaussianBlur(shadow, shadow, cv::Size(0, 0), uniform(g, 3, 8));
  const float darkness = static_cast<float>(uniform(g, 0.2, 0.4));
  const cv::Mat light = lighting(g), grain = texture(g, noise);
  scene.image.create(kSize, CV_8UC3);
  for (int y = 0; y < kSize.height; ++y) {
    const cv::Vec3b* c = colour.ptr<cv::Vec3b>(y);
    const unsigned char* m = mask.ptr<unsigned char>(y);
    const float *l = light.ptr<float>(y), *sh = shadow.ptr<float>(y), *t = grain.ptr<float>(y);
    cv::Vec3b* out = scene.image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < kSize.width; ++x) {
      const float gain = l[x] * (m[x] != 0 ? 1.0f : 1.0f - darkness * sh[x]);
      for (int k = 0; k < 3; ++k)
        out[x][k] = cv::saturate_cast<unsigned char>((c[x][k] + t[x]) * gain);
    }
  }
  cv::GaussianBlur(scene.image, scene.image, cv::Size(0, 0), 0.7);  // optics soften the edges
  cv::Mat depth_noise(kSize, CV_32FC1);
  noise.fill(depth_noise, cv::RNG::NORMAL, 0, 0.0008);
  scene.depth = depth + depth_noise;
  return scene;
}

}  // namespace vqgrasp::data
