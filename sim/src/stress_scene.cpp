#include "omnipitch/sim/stress_scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/random.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/sim/scene.hpp"
#include "scene_writing.hpp"

namespace omnipitch {
namespace {

namespace fs = std::filesystem;
using scene_writing::poseJson;
using scene_writing::relativeTo;

constexpr double kRobotClearance = 0.6;   // robots 52 cm wide stand at least this far apart
constexpr double kCameraClearance = 0.9;  // and this far from the camera robot
constexpr double kFps = 30.0;

std::string poseLines(const nlohmann::json& poses, const std::string& indent) {
  std::string out = "[";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    out += fmt::format("{}\n{}  [{:.3f}, {:.3f}, {:.2f}]", i ? "," : "", indent,
                       poses[i][0].get<double>(), poses[i][1].get<double>(),
                       poses[i][2].get<double>());
  }
  return out + "\n" + indent + "]";
}

}  // namespace

void StressSceneOptions::check() const {
  if (base_scene.empty()) throw InputError("stress scene: no base scene given");
  if (robots < 1 || robots > 20)
    throw InputError("stress scene: " + std::to_string(robots) + " robots; expected 1 .. 20");
  if (frames < 1 || frames > 100000)
    throw InputError("stress scene: " + std::to_string(frames) + " frames; expected 1 .. 100000");
}

std::string sceneText(const nlohmann::json& scene) {
  // Pose lists become placeholders for nlohmann's layout, then are put back one per line.
  nlohmann::json j = scene;
  std::vector<std::pair<std::string, std::string>> lists;
  const auto stash = [&](nlohmann::json& poses, const std::string& indent) {
    const std::string key = "@poses" + std::to_string(lists.size()) + "@";
    lists.emplace_back("\"" + key + "\"", poseLines(poses, indent));
    poses = key;
  };
  if (j.contains("camera_robot") && j["camera_robot"].contains("poses"))
    stash(j["camera_robot"]["poses"], "    ");
  if (j.contains("robots")) {
    for (nlohmann::json& r : j["robots"]) {
      if (r.contains("poses")) stash(r["poses"], "      ");
    }
  }
  std::string text = j.dump(2);
  for (const auto& [key, value] : lists) text.replace(text.find(key), key.size(), value);
  return text + "\n";
}

StressMode parseStressMode(const std::string& text) {
  if (text == "ring") return StressMode::kRing;
  if (text == "drive") return StressMode::kDrive;
  throw InputError("stress mode '" + text + "': expected ring or drive");
}

namespace {

// The camera robot's pose and each other robot's, frame by frame.
struct StressPaths {
  std::vector<Pose2> camera;
  std::vector<std::vector<Pose2>> robots;

  StressPaths(int n, int frames)
      : camera(static_cast<std::size_t>(frames)),
        robots(static_cast<std::size_t>(n), std::vector<Pose2>(static_cast<std::size_t>(frames))) {}
};

// StressMode::kRing: the camera anywhere 3-6 m from the center, each frame a new random
// number of robots standing around the circle's line, the others waiting beyond the +y
// touch line at `wait_y`.
StressPaths ringPaths(int n, int frames, double wait_y, std::mt19937_64& rng) {
  const auto unit = [&rng] { return uniform01(rng); };
  const auto angle = [&] { return M_PI * (2.0 * unit() - 1.0); };
  // Waiting places a metre apart.
  const auto waiting = [&](int i) { return Pose2(-0.5 * (n - 1) + i, wait_y, -M_PI / 2); };
  StressPaths paths(n, frames);
  std::vector<Pose2>& camera = paths.camera;
  std::vector<std::vector<Pose2>>& robots = paths.robots;
  for (int f = 0; f < frames; ++f) {
    const double r = 3.0 + 3.0 * unit(), a = angle();
    const Pose2 cam(r * std::cos(a), r * std::sin(a), angle());
    camera[static_cast<std::size_t>(f)] = cam;
    const int standing = static_cast<int>(unit() * (n + 1)) % (n + 1);
    std::vector<Eigen::Vector2d> placed;
    for (int i = 0; i < n; ++i) {
      Pose2 p = waiting(i);
      for (int attempt = 0; i < standing && attempt < 100; ++attempt) {
        // Around the circle's line, where a robot hides most of it.
        const double rr = std::sqrt(1.5 * 1.5 + (2.5 * 2.5 - 1.5 * 1.5) * unit()), aa = angle();
        const Eigen::Vector2d q(rr * std::cos(aa), rr * std::sin(aa));
        bool free = (q - cam.t).norm() >= kCameraClearance;
        for (const Eigen::Vector2d& o : placed) free = free && (q - o).norm() >= kRobotClearance;
        if (!free) continue;
        placed.push_back(q);
        p = Pose2(q.x(), q.y(), angle());
        break;
      }
      robots[static_cast<std::size_t>(i)][static_cast<std::size_t>(f)] = p;
    }
  }
  return paths;
}

// StressMode::kDrive: the camera driving around the center, the robots back and forth
// along chords through the circle.
StressPaths drivePaths(int n, int frames, std::mt19937_64& rng) {
  const auto unit = [&rng] { return uniform01(rng); };
  const auto angle = [&] { return M_PI * (2.0 * unit() - 1.0); };
  StressPaths paths(n, frames);
  std::vector<Pose2>& camera = paths.camera;
  std::vector<std::vector<Pose2>>& robots = paths.robots;
  constexpr double kCameraRadius = 4.5, kCameraSpeed = 0.5, kRobotSpeed = 1.5;
  constexpr double kChordRadius = 3.2;  // chords stay this near the center: 1.3 m from the camera
  const double phase = angle();
  for (int f = 0; f < frames; ++f) {
    const double a = phase + kCameraSpeed / kCameraRadius * f / kFps;
    // Driving counter-clockwise around the center, facing along the path.
    camera[static_cast<std::size_t>(f)] =
        Pose2(kCameraRadius * std::cos(a), kCameraRadius * std::sin(a), a + M_PI / 2);
  }
  for (int i = 0; i < n; ++i) {
    // A chord: the line through a point within 1.5 m of the center, in a random direction.
    const double qr = 1.5 * std::sqrt(unit()), qa = angle(), dir = angle();
    const Eigen::Vector2d q(qr * std::cos(qa), qr * std::sin(qa));
    const Eigen::Vector2d d(std::cos(dir), std::sin(dir));
    const double along0 = q.dot(d);
    const Eigen::Vector2d foot = q - along0 * d;  // nearest point of the line to the center
    const double half = std::sqrt(kChordRadius * kChordRadius - foot.squaredNorm());
    const double start = 2.0 * half * unit();  // where on the round trip it starts
    for (int f = 0; f < frames; ++f) {
      // Back and forth along [-half, half]: a triangle wave of period 4 half.
      double s = std::fmod(start + kRobotSpeed * f / kFps, 4.0 * half);
      const bool back = s > 2.0 * half;
      const double along = back ? 3.0 * half - s : s - half;
      const Eigen::Vector2d p = foot + along * d;
      robots[static_cast<std::size_t>(i)][static_cast<std::size_t>(f)] =
          Pose2(p.x(), p.y(), back ? dir + M_PI : dir);
    }
  }
  return paths;
}

}  // namespace

nlohmann::json makeStressScene(const StressSceneOptions& options, const std::string& out_dir) {
  options.check();
  const Scene base = loadScene(options.base_scene);
  if (base.robots.empty())
    throw SpecError(options.base_scene + ": robots: the base scene has no robot to copy");
  nlohmann::json raw = readJsonFile(options.base_scene);
  nlohmann::json out = raw;
  out.erase("robots");
  out["field"] = relativeTo(base.field_path, out_dir);
  scene_writing::writeCamera(base, out_dir, &out);
  if (!base.goal_asset.empty()) out["goal_asset"] = relativeTo(base.goal_asset, out_dir);
  out["seed"] = options.seed;

  std::mt19937_64 rng(options.seed);
  // Waiting places beyond the +y touch line.
  const double wait_y = base.field.width_m / 2 + 0.6 * base.field.border_m;
  const StressPaths paths = options.mode == StressMode::kRing
                                ? ringPaths(options.robots, options.frames, wait_y, rng)
                                : drivePaths(options.robots, options.frames, rng);

  nlohmann::json cam_json = {{"body_asset", relativeTo(base.body_asset, out_dir)},
                             {"poses", nlohmann::json::array()}};
  for (const Pose2& p : paths.camera) cam_json["poses"].push_back(poseJson(p));
  out["camera_robot"] = cam_json;
  const std::string asset = relativeTo(base.robots.front().asset_path, out_dir);
  out["robots"] = nlohmann::json::array();
  for (const std::vector<Pose2>& path : paths.robots) {
    nlohmann::json poses = nlohmann::json::array();
    for (const Pose2& p : path) poses.push_back(poseJson(p));
    out["robots"].push_back({{"asset", asset}, {"poses", poses}});
  }
  return out;
}

}  // namespace omnipitch
