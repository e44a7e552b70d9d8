// The localizer on fuzzed frames and calibrations. The first 8 bytes set the image size
// (80 .. 335 x 60 .. 251 px) and a calibration: the mirror center off the image's middle
// (up to +-32 px), the focal length (0.6 .. 1.4 x the default mirror's, scaled) and the
// viewpoint height (0.5 .. 1 m), the polynomial's degree (2 .. 8), and whether the paper's
// pipeline runs alone; the rest are the frame's grey levels, repeated to fill it.
// A calibration the mirror model refuses ends the input quietly; the localizer must take
// every frame without a crash, a hang or an exception.

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>

#include "fuzz_input.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

using namespace omnipitch;

namespace {
const FieldSpec& field() {
  static const FieldSpec f = loadFieldSpec(OMNIPITCH_SOURCE_DIR "/scenes/fields/msl2023.json");
  return f;
}
const MirrorSpec& defaultMirror() {
  static const MirrorSpec m = loadMirrorSpec(OMNIPITCH_SOURCE_DIR "/scenes/mirrors/default.json");
  return m;
}
// The localizers the header's first 8 bytes make (with and without the model fit), built
// once per header: fitting a calibration and building a localizer's field grid take most
// of a second under the sanitizers, and most inputs differ only in their pixels. None
// where the mirror model or the calibration fit refuses the header.
struct Localizers {
  std::unique_ptr<Localizer> full, paper_only;
};
const std::optional<Localizers>& localizersFor(const std::uint8_t* header) {
  static std::map<std::array<std::uint8_t, 7>, std::optional<Localizers>> cache;
  std::array<std::uint8_t, 7> key;
  std::copy(header, header + 7, key.begin());
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  if (cache.size() > 1024) cache.clear();
  std::optional<Localizers>& entry = cache[key];
  MirrorSpec mirror = defaultMirror();
  const int width = 80 + header[0], height = 60 + header[1] * 3 / 4;
  const double scale = static_cast<double>(width) / mirror.width;
  mirror.width = width;
  mirror.height = height;
  mirror.cx = (width - 1) / 2.0 + (static_cast<int>(header[2]) - 128) / 4.0;
  mirror.cy = (height - 1) / 2.0 + (static_cast<int>(header[3]) - 128) / 4.0;
  mirror.focal_px *= scale * (0.6 + 0.8 * header[4] / 255.0);
  mirror.viewpoint_height_m = 0.5 + 0.5 * header[5] / 255.0;
  const int degree = 2 + header[6] % 7;
  try {
    const OmniCamera camera(mirrorSpecFromJson(toJson(mirror), "fuzzed mirror"));
    const RadialCalibration calibration =
        calibrateCamera(camera, degree, 0.98 * std::min(10.0, camera.floorRangeM())).calibration;
    LocalizerSetup setup;
    setup.image_size = cv::Size(width, height);
    setup.rim_px = camera.rimRadiusPx();
    setup.body_radius_m = 0.0;
    LocalizerSetup paper = setup;
    paper.options.model_fit = false;
    entry = Localizers{std::make_unique<Localizer>(makeLocalizer(calibration, field(), setup)),
                       std::make_unique<Localizer>(makeLocalizer(calibration, field(), paper))};
  } catch (const std::exception&) {
  }
  return entry;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 9) return 0;
  const int width = 80 + data[0], height = 60 + data[1] * 3 / 4;
  const std::optional<Localizers>& localizers = localizersFor(data);
  if (!localizers) return 0;  // a mirror or calibration refused with its reason
  cv::Mat frame(height, width, CV_8U);
  for (int i = 0; i < width * height; ++i)
    frame.data[i] = data[8 + static_cast<std::size_t>(i) % (size - 8)];
  (data[7] & 1 ? localizers->paper_only : localizers->full)->localize(frame);
  return 0;
}
