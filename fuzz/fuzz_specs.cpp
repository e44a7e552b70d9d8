// The JSON readers of specs and scenes: the first byte picks the reader (the digits '0' ..
// '4': field spec, mirror spec, scene, radial calibration, camera file), the rest is the
// file. A calibration is checked against frames of a few sizes. A camera is read as if it stood in
// scenes/cameras/ and traced at a few pixels. A scene is read as if it stood in the project's
// scenes/ folder, so that its fields, mirrors and assets resolve.

#include <cstddef>
#include <cstdint>
#include <utility>

#include "fuzz_input.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/mirror/camera_spec.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/sim/scene.hpp"

using namespace omnipitch;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string path = fuzz::writeInput(data + 1, size - 1, "spec.json");
  fuzz::expectCleanErrors([&] {
    switch ((data[0] + 2) % 5) {  // '0' (48) -> 0 .. '4' (52) -> 4
      case 0:
        loadFieldSpec(path);
        break;
      case 1:
        loadMirrorSpec(path);
        break;
      case 2:
        sceneFromJson(readJsonFile(path), OMNIPITCH_SOURCE_DIR "/scenes/fuzzed.json");
        break;
      case 3: {
        // The calibration, then frames of several sizes checked against it: its own size,
        // a frame without its center, a row of one pixel.
        const RadialCalibration c = RadialCalibration::load(path);
        for (const auto& [width, height] : {std::pair{640, 480}, {1, 1}, {16384, 1}, {1024, 768}}) {
          try {
            c.checkFrame("frame.png", width, height, path);
          } catch (const InputError&) {  // a frame that does not fit: the clean error
          }
        }
        break;
      }
      default: {
        const auto camera =
            cameraFromJson(readJsonFile(path), path, OMNIPITCH_SOURCE_DIR "/scenes/cameras");
        for (const double share : {0.0, 0.3, 0.7, 1.0}) {
          const Eigen::Vector2d px =
              camera->center() + Eigen::Vector2d(share * camera->rimRadiusPx(), 0.0);
          camera->backProject(px);
          camera->floorToPixel({share * 5.0, 1.0});
        }
      }
    }
  });
  return 0;
}
