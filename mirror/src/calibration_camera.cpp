#include "omnipitch/mirror/calibration_camera.hpp"

#include <cmath>
#include <string>

#include "omnipitch/common/error.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"

namespace omnipitch {

CalibrationCamera::CalibrationCamera(RadialCalibration calibration, double viewpoint_height_m,
                                     int width, int height, double rim_radius_px)
    : calibration_(std::move(calibration)),
      height_m_(viewpoint_height_m),
      width_(width),
      height_(height),
      rim_radius_px_(rim_radius_px > 0 ? rim_radius_px : calibration_.maxRadiusPx()) {
  if (!(rim_radius_px >= 0) || !std::isfinite(rim_radius_px))
    throw InputError("rim radius " + std::to_string(rim_radius_px) +
                     " px: expected >= 0 (0: the calibration's reach)");
  if (!(viewpoint_height_m > 0.0) || !std::isfinite(viewpoint_height_m))
    throw InputError("viewpoint height " + std::to_string(viewpoint_height_m) +
                     " m: expected a finite number > 0");
  if (width <= 0 || height <= 0 || width > kMaxImageSidePx || height > kMaxImageSidePx)
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected 1 .. 16384 pixels a side");
  if (!inImage(calibration_.center()))
    throw InputError("the calibration's center lies outside a " + std::to_string(width) + "x" +
                     std::to_string(height) + " image");
}

std::optional<Ray> CalibrationCamera::backProject(const Eigen::Vector2d& pixel) const {
  if (!inImage(pixel)) return std::nullopt;
  const std::optional<Eigen::Vector2d> floor = calibration_.pixelToFloor(pixel);
  if (!floor) return std::nullopt;
  const Eigen::Vector3d origin = viewpoint();
  return Ray{origin, (Eigen::Vector3d(floor->x(), floor->y(), 0.0) - origin).normalized()};
}

}  // namespace omnipitch
