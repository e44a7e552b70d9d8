#pragma once
// Occlusion stress scenes: robots around and through the center circle, seeded, so that
// an evaluation sweeps the circle's visibility from none to total.
//
//   ring:  every frame is independent: the camera robot stands 3 to 6 m from the center
//          spot, facing anywhere, and a random number of robots (0 .. N) stand at random
//          1.5 to 2.5 m from the center, on and around the circle's line; the others wait
//          on the border beyond a touch line.
//   drive: the camera robot circles the center spot 4.5 m out at 0.5 m/s while N robots
//          drive back and forth along random chords through the circle at 1.5 m/s.
//
// Everything else (field, mirror, goals, ball, clutter, looks) comes from a base scene;
// the paths in the written scene are relative to where it is written.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace omnipitch {

enum class StressMode { kRing, kDrive };

struct StressSceneOptions {
  std::string base_scene;  // scene file whose field, mirror, assets and looks are kept
  StressMode mode = StressMode::kRing;
  int robots = 6;
  int frames = 300;
  std::uint64_t seed = 1;

  void check() const;
};

/// The scene as JSON, its paths relative to `out_dir`.
nlohmann::json makeStressScene(const StressSceneOptions& options, const std::string& out_dir);

/// A scene as text: JSON indented by two, with each pose list one pose a line.
std::string sceneText(const nlohmann::json& scene);

StressMode parseStressMode(const std::string& text);

}  // namespace omnipitch
