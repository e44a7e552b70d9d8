#pragma once
// Rendered labs, drawn from a seed: what real labs show that a tournament hall does not, so
// that the localizer's evidence checks are tested on it in CI (`omnipitch lab-scene`).
//
//   the field    6 x 4 m or 8 x 6 m, lines 8-10 cm; the carpet ends in a straight edge
//                0.1-0.5 m beyond the outer lines (declared in the field spec's
//                run_off_edges_m, as a team that knows its lab would)
//   the room     walls 0.2-0.6 m beyond the carpet's edge on every side, 3-5 pieces of
//                furniture against them (tables, cabinets, chairs), 2-4 tape marks and a
//                mat on the carpet beyond the lines
//   people       1-3 on the field, standing, sitting on a chair or kneeling (clutter
//                shapes, omnipitch/sim/mesh.hpp), in dark or bright clothes; 0-2 other
//                robots; the camera robot 0.3 m or more from each (beyond its extent)
//   the camera   a black cross of support rods (four struts 90 degrees apart, turned at
//                random), over-exposure (gain 1.0-1.4: the lines and the walls saturate),
//                an over-exposed rim (the gain rising to 1.5-3 from 0.8-0.9 of the rim's
//                radius out), a colour cast (none, cyan or pink) on everything it sees,
//                uneven light, worn lines, blur, focus blur towards the rim (sigma 0-1.5
//                px there) and noise
//   the frames   independent: the camera robot anywhere on the field, facing anywhere
//
// The mirror, the camera robot's body, the robots' and the goals' assets come from a base
// scene.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace omnipitch {

struct LabSceneOptions {
  std::string base_scene;  // scene file whose mirror and assets are kept
  int frames = 40;
  std::uint64_t seed = 1;

  /// Throws InputError naming the option and the value.
  void check() const;
};

struct LabScene {
  nlohmann::json scene;  // its "field" names field_file
  nlohmann::json field;  // the field spec, to be written as field_file
};

/// The lab of `options.seed`, its paths relative to `out_dir`; the scene's field spec is
/// `field_file` (a name in `out_dir`). Throws SpecError for a base scene that cannot be
/// read or has no robot asset.
LabScene makeLabScene(const LabSceneOptions& options, const std::string& out_dir,
                      const std::string& field_file);

}  // namespace omnipitch
