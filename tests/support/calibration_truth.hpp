#pragma once
// A calibration and poses scored against the renderer's truth: the tests of calib refine
// and calib bootstrap.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch::test {

/// The largest floor-distance error of `calibration` against `camera`: every 0.25 m from
/// `from_m` out to `to_m`, on 16 azimuths; infinity where the calibration maps no floor
/// point the camera sees.
inline double floorErrorM(const CameraModel& camera, const RadialCalibration& calibration,
                          double from_m, double to_m) {
  double worst = 0;
  for (double d = from_m; d <= to_m + 1e-9; d += 0.25) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * k / 16;
      const Eigen::Vector2d floor(d * std::cos(a), d * std::sin(a));
      const std::optional<Eigen::Vector2d> pixel = camera.floorToPixel(floor);
      const std::optional<Eigen::Vector2d> seen =
          pixel ? calibration.pixelToFloor(*pixel) : std::nullopt;
      if (!seen) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, (*seen - floor).norm());
    }
  }
  return worst;
}

/// Position error of a pose, the field's center twin folded in.
inline double foldedErrorM(const Pose2& estimate, const Pose2& truth) {
  return std::min((estimate.t - truth.t).norm(), (estimate.centerTwin().t - truth.t).norm());
}

}  // namespace omnipitch::test
