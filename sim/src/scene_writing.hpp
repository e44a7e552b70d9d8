#pragma once
// Private: what the scene generators (stress_scene.cpp, lab_scene.cpp) write alike.

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "omnipitch/common/units.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/sim/scene.hpp"

namespace omnipitch::scene_writing {

/// A pose as the scene files hold it: millimetres and hundredths of a degree (short files,
/// exact enough).
inline nlohmann::json poseJson(const Pose2& p) {
  const auto round = [](double v, double unit) { return std::round(v / unit) * unit; };
  return {round(p.x(), 1e-3), round(p.y(), 1e-3), round(wrapAngle(p.theta) * kDegPerRad, 1e-2)};
}

/// `path` as the written scene names it: relative to the folder it is written to.
inline std::string relativeTo(const std::string& path, const std::string& out_dir) {
  namespace fs = std::filesystem;
  return fs::relative(fs::absolute(path), fs::absolute(out_dir)).generic_string();
}

/// The base scene's camera in a scene written to `out_dir`: its `mirror` file, or its
/// `camera` object whole, the calibration file it names relative to `out_dir`.
inline void writeCamera(const Scene& base, const std::string& out_dir, nlohmann::json* out) {
  out->erase("mirror");
  out->erase("camera");
  if (!base.camera) {
    (*out)["mirror"] = relativeTo(base.mirror_path, out_dir);
    return;
  }
  nlohmann::json camera = base.camera->json;
  if (camera.contains("calibration"))
    camera["calibration"] = relativeTo(camera["calibration"].get<std::string>(), out_dir);
  (*out)["camera"] = camera;
}

}  // namespace omnipitch::scene_writing
