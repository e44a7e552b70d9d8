#include "omnipitch/mirror/camera_spec.hpp"

#include <cmath>
#include <filesystem>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/mirror/calibration_camera.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/profile_camera.hpp"

namespace omnipitch {

namespace {

std::unique_ptr<CameraModel> build(const nlohmann::json& json, const std::string& source,
                                   const std::string& folder) {
  if (!json.is_object()) throw SpecError(source + ": a camera is a JSON object");
  nlohmann::json rest = json;
  const nlohmann::json* given = json.contains("kind") ? &json["kind"] : nullptr;
  const std::string kind = given && given->is_string() ? given->get<std::string>() : std::string();
  rest.erase("kind");
  if (kind == "hyperbolic") return std::make_unique<OmniCamera>(mirrorSpecFromJson(rest, source));
  if (kind == "profile")
    return std::make_unique<ProfileCamera>(profileCameraSpecFromJson(rest, source));
  if (kind != "calibration") {
    throw SpecError(source + ": field 'kind' = \"" + kind +
                    "\": expected hyperbolic, profile or calibration");
  }
  JsonObjectReader r(rest, source);
  const std::string path = (std::filesystem::path(folder) / r.string("calibration")).string();
  RadialCalibration calibration = RadialCalibration::load(path);
  const auto& tilt = calibration.tilt();
  const double height = tilt ? r.number("viewpoint_height_m", tilt->viewpoint_height_m)
                             : r.number("viewpoint_height_m");
  // The image size is the camera's, not the calibration's: said, never guessed.
  const int width = r.integer("width");
  const int rows = r.integer("height");
  const double rim = r.number("rim_radius_px", 0.0);
  r.finish();
  return std::make_unique<CalibrationCamera>(std::move(calibration), height, width, rows, rim);
}

}  // namespace

std::unique_ptr<CameraModel> cameraFromJson(const nlohmann::json& json, const std::string& source,
                                            const std::string& folder) {
  try {
    return build(json, source, folder);
  } catch (const SpecError&) {
    throw;  // names its file already
  } catch (const InputError& e) {
    throw SpecError(source + ": " + e.what());
  }
}

std::unique_ptr<CameraModel> loadCamera(const std::string& path) {
  return cameraFromJson(readJsonFile(path), path,
                        std::filesystem::path(path).parent_path().string());
}

}  // namespace omnipitch
