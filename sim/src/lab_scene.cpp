#include "omnipitch/sim/lab_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/random.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "omnipitch/sim/scene.hpp"
#include "scene_writing.hpp"

namespace omnipitch {
namespace {

using scene_writing::poseJson;
using scene_writing::relativeTo;

// The camera robot's center stays this far beyond the reach of what stands on the field
// (its body's 0.24 m radius and a hand's width).
constexpr double kCameraRobotClearanceM = 0.3;
constexpr double kRobotReachM = 0.25;  // an MSL robot's octagon
constexpr double kWallM = 0.2;         // a wall's thickness

// The two lab fields: 6 x 4 m (scenes/fields/lab6x4.json's markings) and 8 x 6 m.
FieldSpec labField(bool small) {
  struct Sizes {
    const char* name;
    double length, width, line, circle, penalty_w, penalty_d, goal_area_w, goal_area_d, corner,
        penalty_mark, goal_w;
  };
  static constexpr Sizes kSmall{
      "6 x 4 m lab field (generated)", 6.0, 4.0, 0.08, 0.6, 2.4, 0.8, 1.4, 0.3, 0.25, 1.2, 2.4};
  static constexpr Sizes kLarge{
      "8 x 6 m lab field (generated)", 8.0, 6.0, 0.1, 1.0, 3.0, 1.0, 1.8, 0.4, 0.35, 1.6, 2.0};
  const Sizes& z = small ? kSmall : kLarge;
  FieldSpec f;
  f.name = z.name;
  f.length_m = z.length;
  f.width_m = z.width;
  f.line_width_m = z.line;
  f.center_circle_radius_m = z.circle;
  f.penalty_area = {z.penalty_w, z.penalty_d};
  f.goal_area = {z.goal_area_w, z.goal_area_d};
  f.corner_arc_radius_m = z.corner;
  f.penalty_mark_distance_m = z.penalty_mark;
  f.mark_diameter_m = 0.1;
  f.goal.width_m = z.goal_w;
  f.border_m = 1.0;
  return f;
}

struct Box {
  Eigen::Vector2d center;
  Eigen::Vector3d size;  // l, w, h
  double yaw_deg = 0;
  Eigen::Vector3d color;
  std::optional<Posture> person = std::nullopt;  // none: a box
};

nlohmann::json colorJson(const Eigen::Vector3d& c, const Eigen::Vector3d& cast) {
  const Eigen::Vector3d v = c.cwiseProduct(cast).cwiseMin(1.0).cwiseMax(0.0);
  return {v.x(), v.y(), v.z()};
}

nlohmann::json boxJson(const Box& b, const Eigen::Vector3d& cast) {
  nlohmann::json j = {{"center_m", {b.center.x(), b.center.y()}},
                      {"size_m", {b.size.x(), b.size.y(), b.size.z()}},
                      {"yaw_deg", b.yaw_deg},
                      {"color", colorJson(b.color, cast)}};
  if (b.person) j["shape"] = postureName(*b.person);
  return j;
}

// The room around a field of half-sizes (hx, hy) whose carpet ends `edge` beyond the
// lines: four walls, furniture against them, tape and a mat on the carpet.
std::vector<Box> room(double hx, double hy, double edge, std::mt19937_64& rng) {
  std::vector<Box> boxes;
  const auto grey = [&] {
    const double g = uniformIn(rng, 0.55, 0.8);
    return Eigen::Vector3d(g, g * uniformIn(rng, 0.95, 1.02), g * uniformIn(rng, 0.9, 1.05));
  };
  // Walls: each side 0.2-0.6 m beyond the carpet's edge.
  const std::array<double, 4> gap = {uniformIn(rng, 0.2, 0.6), uniformIn(rng, 0.2, 0.6),
                                     uniformIn(rng, 0.2, 0.6), uniformIn(rng, 0.2, 0.6)};
  const double wx_pos = hx + edge + gap[0] + kWallM / 2, wx_neg = hx + edge + gap[1] + kWallM / 2;
  const double wy_pos = hy + edge + gap[2] + kWallM / 2, wy_neg = hy + edge + gap[3] + kWallM / 2;
  const double span_x = wx_pos + wx_neg + kWallM, span_y = wy_pos + wy_neg + kWallM;
  const double mid_x = (wx_pos - wx_neg) / 2, mid_y = (wy_pos - wy_neg) / 2;
  boxes.push_back({{mid_x, wy_pos}, {span_x, kWallM, 2.5}, 0, grey()});
  boxes.push_back({{mid_x, -wy_neg}, {span_x, kWallM, 2.5}, 0, grey()});
  boxes.push_back({{wx_pos, mid_y}, {kWallM, span_y, 2.5}, 0, grey()});
  boxes.push_back({{-wx_neg, mid_y}, {kWallM, span_y, 2.5}, 0, grey()});
  // Furniture against the walls, inside them: tables, cabinets, chairs.
  const int pieces = 3 + static_cast<int>(uniform01(rng) * 3);
  for (int k = 0; k < pieces; ++k) {
    const int kind = static_cast<int>(uniform01(rng) * 3);
    const Eigen::Vector3d size = kind == 0   ? Eigen::Vector3d(1.2, 0.6, 0.75)
                                 : kind == 1 ? Eigen::Vector3d(0.9, 0.45, 1.8)
                                             : Eigen::Vector3d(0.45, 0.45, 0.9);
    const Eigen::Vector3d color(uniformIn(rng, 0.2, 0.6), uniformIn(rng, 0.15, 0.45),
                                uniformIn(rng, 0.1, 0.5));
    const int side = static_cast<int>(uniform01(rng) * 4);
    const double yaw = uniformIn(rng, -6, 6);
    if (side < 2) {  // along a wall at +-y
      const double y =
          side == 0 ? wy_pos - kWallM / 2 - size.y() / 2 : -wy_neg + kWallM / 2 + size.y() / 2;
      boxes.push_back({{uniformIn(rng, -hx, hx), y}, size, yaw, color});
    } else {  // along a wall at +-x, turned to face the field
      const double x =
          side == 2 ? wx_pos - kWallM / 2 - size.y() / 2 : -wx_neg + kWallM / 2 + size.y() / 2;
      boxes.push_back({{x, uniformIn(rng, -hy, hy)}, size, 90 + yaw, color});
    }
  }
  // Tape on the run-off, along the axes, and a mat.
  const int tapes = 2 + static_cast<int>(uniform01(rng) * 3);
  static const std::array<Eigen::Vector3d, 4> kTape = {
      Eigen::Vector3d(0.9, 0.8, 0.1), Eigen::Vector3d(0.15, 0.3, 0.8),
      Eigen::Vector3d(0.8, 0.15, 0.1), Eigen::Vector3d(0.85, 0.85, 0.8)};
  for (int k = 0; k < tapes; ++k) {
    const double along = uniformIn(rng, 0.3, 1.0), out = uniformIn(rng, 0.1, std::max(0.12, edge));
    const Eigen::Vector3d color = kTape[static_cast<std::size_t>(uniform01(rng) * 4) % 4];
    const bool on_y = uniform01(rng) < 0.5;
    const double sign = uniform01(rng) < 0.5 ? -1 : 1;
    if (on_y) {
      boxes.push_back(
          {{uniformIn(rng, -hx, hx), sign * (hy + out)}, {along, 0.05, 0.003}, 0, color});
    } else {
      boxes.push_back(
          {{sign * (hx + out), uniformIn(rng, -hy, hy)}, {0.05, along, 0.003}, 0, color});
    }
  }
  boxes.push_back({{uniformIn(rng, -hx, hx), -(hy + std::max(0.35, edge))},
                   {1.0, 0.6, 0.01},
                   uniformIn(rng, -10, 10),
                   {0.85, 0.75, 0.15}});
  return boxes;
}

}  // namespace

void LabSceneOptions::check() const {
  if (base_scene.empty()) throw InputError("lab scene: no base scene given");
  if (frames < 1 || frames > 100000)
    throw InputError("lab scene: " + std::to_string(frames) + " frames; expected 1 .. 100000");
}

LabScene makeLabScene(const LabSceneOptions& options, const std::string& out_dir,
                      const std::string& field_file) {
  options.check();
  const Scene base = loadScene(options.base_scene);
  if (base.robots.empty())
    throw SpecError(options.base_scene + ": robots: the base scene has no robot to copy");
  std::mt19937_64 rng(options.seed);

  FieldSpec field = labField(uniform01(rng) < 0.5);
  const double edge = uniformIn(rng, 0.1, 0.5);
  field.run_off_edges_m = {edge};
  field.check();
  const double hx = field.length_m / 2, hy = field.width_m / 2;

  // The colour cast: none, cyan or pink, on everything the camera sees.
  const int cast_kind = static_cast<int>(uniform01(rng) * 3);
  const double strength = uniformIn(rng, 0.5, 1.0);
  const Eigen::Vector3d cast =
      cast_kind == 0 ? Eigen::Vector3d(1, 1, 1)
      : cast_kind == 1
          ? Eigen::Vector3d(1 - 0.15 * strength, 1 + 0.04 * strength, 1 + 0.1 * strength)
          : Eigen::Vector3d(1 + 0.12 * strength, 1 - 0.1 * strength, 1 + 0.05 * strength);

  nlohmann::json clutter = nlohmann::json::array();
  for (const Box& b : room(hx, hy, edge, rng)) clutter.push_back(boxJson(b, cast));
  // What stands on the field (people, robots): where, and how far its parts reach.
  struct Taken {
    Eigen::Vector2d at;
    double reach_m;
  };
  std::vector<Taken> taken;
  // A spot at least `margin` inside the outer lines, clear of everything placed: the first
  // of 100 draws that is (the last one if none is, on a field that crowded).
  const auto clearSpot = [&](double reach_m, double margin_m) {
    Eigen::Vector2d at;
    for (int draw = 0; draw < 100; ++draw) {
      at = {uniformIn(rng, -hx + margin_m, hx - margin_m),
            uniformIn(rng, -hy + margin_m, hy - margin_m)};
      if (std::all_of(taken.begin(), taken.end(),
                      [&](const Taken& q) { return (q.at - at).norm() >= q.reach_m + reach_m; }))
        break;
    }
    taken.push_back({at, reach_m});
    return at;
  };
  // People on the field: standing (0.3 x 0.5 x 1.75 m), sitting on a chair (0.6 x 0.5 x
  // 1.3 m) or kneeling (0.7 x 0.5 x 1.2 m), in dark or bright clothes.
  const int people = 1 + static_cast<int>(uniform01(rng) * 3);
  for (int k = 0; k < people; ++k) {
    const double posture = uniform01(rng);
    Box person;
    person.size = posture < 0.5   ? Eigen::Vector3d(0.3, 0.5, 1.75)
                  : posture < 0.8 ? Eigen::Vector3d(0.6, 0.5, 1.3)
                                  : Eigen::Vector3d(0.7, 0.5, 1.2);
    person.person = posture < 0.5   ? Posture::kStanding
                    : posture < 0.8 ? Posture::kSitting
                                    : Posture::kKneeling;
    person.center = clearSpot(person.size.head<2>().norm() / 2, 0.3);
    person.yaw_deg = uniformIn(rng, -180, 180);
    const double g = uniform01(rng) < 0.7 ? uniformIn(rng, 0.08, 0.35) : uniformIn(rng, 0.6, 0.9);
    person.color = {g, g * uniformIn(rng, 0.8, 1.2), g * uniformIn(rng, 0.8, 1.4)};
    clutter.push_back(boxJson(person, cast));
  }
  const std::string asset = relativeTo(base.robots.front().asset_path, out_dir);
  nlohmann::json robots = nlohmann::json::array();
  const int others = static_cast<int>(uniform01(rng) * 3);
  for (int k = 0; k < others; ++k) {
    const Eigen::Vector2d at = clearSpot(kRobotReachM, 0.4);
    robots.push_back(
        {{"asset", asset}, {"pose", poseJson(Pose2(at.x(), at.y(), uniformIn(rng, -M_PI, M_PI)))}});
  }

  // Independent frames anywhere on the field, clear of the people and robots.
  nlohmann::json poses = nlohmann::json::array();
  while (static_cast<int>(poses.size()) < options.frames) {
    const Pose2 p(uniformIn(rng, -hx + 0.2, hx - 0.2), uniformIn(rng, -hy + 0.2, hy - 0.2),
                  uniformIn(rng, -M_PI, M_PI));
    if (std::all_of(taken.begin(), taken.end(), [&](const Taken& q) {
          return (q.at - p.t).norm() >= q.reach_m + kCameraRobotClearanceM;
        }))
      poses.push_back(poseJson(p));
  }

  const double cross = uniformIn(rng, 0, 90);
  LabScene lab;
  lab.field = toJson(field);
  Scene defaults;
  lab.scene = {
      {"field", field_file},
      {"seed", options.seed},
      {"camera_robot", {{"body_asset", relativeTo(base.body_asset, out_dir)}, {"poses", poses}}},
      {"robots", robots},
      {"ball",
       {{"position_m",
         {uniformIn(rng, -hx + 0.5, hx - 0.5), uniformIn(rng, -hy + 0.5, hy - 0.5)}}}},
      {"clutter", clutter},
      {"colors",
       {{"carpet", colorJson(defaults.colors.carpet, cast)},
        {"lines", colorJson(defaults.colors.lines, cast)},
        {"sky", colorJson(defaults.colors.sky, cast)},
        {"line_wear", uniformIn(rng, 0.0, 0.4)}}},
      {"floor_light", {{"min", uniformIn(rng, 0.5, 0.9)}, {"cell_m", uniformIn(rng, 2.0, 4.0)}}},
      {"mirror_struts",
       {{"azimuths_deg", {cross, cross + 90, cross + 180, cross + 270}},
        {"width_px", uniformIn(rng, 8, 16)}}},
      {"sensor",
       {{"exposure", uniformIn(rng, 1.0, 1.4)},
        {"blur_sigma_px", uniformIn(rng, 0.5, 1.0)},
        {"noise_sigma", uniformIn(rng, 2.0, 4.0)},
        {"over_exposure_gain", uniformIn(rng, 1.5, 3.0)},
        {"over_exposure_from", uniformIn(rng, 0.8, 0.9)},
        {"focus_blur_rim_px", uniformIn(rng, 0.0, 1.5)}}}};
  scene_writing::writeCamera(base, out_dir, &lab.scene);
  if (!base.goal_asset.empty()) lab.scene["goal_asset"] = relativeTo(base.goal_asset, out_dir);
  return lab;
}

}  // namespace omnipitch
