#pragma once
// What a mirror designer wants to know about a camera at a glance: its parameters, the
// equivalent unified model, where the image stops showing the floor, the ground
// resolution at the distances a localizer cares about, and how well the paper's radial
// polynomial calibration fits it.

#include <nlohmann/json.hpp>

#include <iosfwd>

#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

struct MirrorInfoOptions {
  int calib_degree = kDefaultCalibrationDegree;  // degree of the radial polynomial fitted
  double calib_max_distance_m =
      kDefaultCalibrationDistanceM;  // the fit covers floor distances 0 .. this, metres
};

/// The report as JSON; for a hyperbolic mirror the keys `a_m`, `b_m`,
/// `viewpoint_height_m`, `focal_px`, `cx`, `cy`, `width`, `height`, `xi`, `gamma_px`,
/// `horizon_radius_px` are a contract; for any other camera `kind`, `width`, `height`,
/// `cx`, `cy`, `viewpoint_height_m` and `viewpoint_spread_m` (camera_model.hpp).
nlohmann::json mirrorInfo(const CameraModel& camera, const MirrorInfoOptions& options);

/// The same report as aligned text.
void printMirrorInfo(const nlohmann::json& info, std::ostream& out);

}  // namespace omnipitch
