#pragma once
// A camera as the renderer and the calibration code see it: which world ray each pixel
// sees, and which pixel sees a floor point. Three kinds implement it:
//   - OmniCamera (omni_camera.hpp): a pinhole under a hyperbolic mirror, closed form or
//     exact reflection for a mounting that is not ideal;
//   - ProfileCamera (profile_camera.hpp): a pinhole or an orthographic camera under any
//     mirror of revolution, by exact reflection on its profile z(r);
//   - CalibrationCamera (calibration_camera.hpp): a team's radial calibration seen from a
//     viewpoint at a given height (each pixel's ray through its floor point).
// Image convention (omni_camera.hpp): the column grows with the robot's x, the row with
// its y, pixel centers at integer coordinates; the robot frame's origin is on the floor
// under the camera's axis.

#include <Eigen/Core>

#include <optional>
#include <string>

namespace omnipitch {

/// A half-line in the robot frame; `direction` has unit length.
struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
};

/// Ground resolution around the robot at one floor distance, centimetres per pixel.
struct GroundResolution {
  double radial_cm_per_px;
  double tangential_cm_per_px;
};

class CameraModel {
 public:
  virtual ~CameraModel() = default;

  /// "hyperbolic", "profile" or "calibration".
  virtual std::string kind() const = 0;
  virtual int width() const = 0;  // image size, pixels
  virtual int height() const = 0;
  /// The image of the camera's axis (what a radial calibration is centred on).
  virtual Eigen::Vector2d center() const = 0;
  /// Where a single viewpoint would sit (robot frame): for a central camera the point
  /// every ray passes through; for one that is not, the point nearest to its rays in the
  /// least-squares sense (what the renderer draws its cube map around).
  virtual Eigen::Vector3d viewpoint() const = 0;
  /// Image radius inside which pixels see the mirror (the rim, or a calibration's reach).
  virtual double rimRadiusPx() const = 0;
  /// Whether the pixel-to-floor map depends on the pixel's radius only (no tilt, no
  /// mounting error): then one azimuth describes it.
  virtual bool isRadial() const = 0;
  /// The world ray seen by a pixel; none off the image or where it sees no mirror.
  virtual std::optional<Ray> backProject(const Eigen::Vector2d& pixel) const = 0;
  /// The pixel that sees a floor point (robot frame); none where none does. The default
  /// searches the pixel's radius along the point's azimuth (right for radial cameras:
  /// the floor distance grows with the radius, and the image azimuth is the floor's).
  virtual std::optional<Eigen::Vector2d> floorToPixel(const Eigen::Vector2d& p_on_floor) const;

  /// The rim's radius or the image's diagonal, whichever is smaller: no pixel beyond it
  /// sees anything (what searches along a radius stop at).
  double seenRadiusPx() const;
  /// Whether the pixel lies on the image, [-0.5, width - 0.5] x [-0.5, height - 0.5].
  bool inImage(const Eigen::Vector2d& pixel) const;
  /// Floor point (robot frame, metres) seen at a pixel; none above the horizon.
  std::optional<Eigen::Vector2d> pixelToFloor(const Eigen::Vector2d& pixel) const;
  /// Radial and tangential ground resolution at a floor distance, the mean over 36
  /// azimuths; none where the floor at that distance is not seen all around.
  std::optional<GroundResolution> groundResolution(double distance_m) const;
  /// The floor distance (metres) out to which the floor is seen in every direction: the
  /// mirror rim, the image border or the horizon, whichever cuts first. Infinity when the
  /// floor is seen to the horizon all around.
  double floorRangeM() const;
  /// The largest distance (metres) between viewpoint() and a ray of a pixel that sees the
  /// floor, along the +u image axis: 0 for a central camera; for one that is not, what
  /// sets how far from exact the renderer's cube map is (an object at distance D is seen
  /// up to about this / D radians off).
  double viewpointSpreadM() const;
};

}  // namespace omnipitch
