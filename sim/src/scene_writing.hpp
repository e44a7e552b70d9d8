#pragma once
// Private: what the scene generators (stress_scene.cpp, lab_scene.cpp) write alike.

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "omnipitch/common/units.hpp"
#include "omnipitch/field/pose2.hpp"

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

}  // namespace omnipitch::scene_writing
