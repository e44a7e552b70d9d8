#pragma once
// A camera as data (scenes/cameras/README.md): a JSON object whose "kind" says which model
// the rest describes,
//   "hyperbolic"   the keys of a mirror spec (scenes/mirrors/)     -> OmniCamera
//   "profile"      a mirror of revolution (profile_camera.hpp)     -> ProfileCamera
//   "calibration"  "calibration": a radial calibration file (any `localize --calib` reads),
//                  "viewpoint_height_m" (default: the calibration's tilt height, if it has
//                  one), "width" and "height" (the frames' size, pixels), "rim_radius_px"
//                  (where the mirror's image ends; default: the calibration's reach)
//                                                                   -> CalibrationCamera
// Paths inside are relative to the file the object is in.

#include <nlohmann/json.hpp>

#include <memory>
#include <string>

#include "omnipitch/mirror/camera_model.hpp"

namespace omnipitch {

/// Throws SpecError naming `source` and the field. `folder`: what relative paths inside are
/// relative to.
std::unique_ptr<CameraModel> cameraFromJson(const nlohmann::json& json, const std::string& source,
                                            const std::string& folder);
std::unique_ptr<CameraModel> loadCamera(const std::string& path);

}  // namespace omnipitch
