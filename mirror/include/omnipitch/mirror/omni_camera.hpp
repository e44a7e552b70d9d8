#pragma once
// A pinhole camera looking up into a hyperbolic mirror (Baker & Nayar 1999, "A Theory of
// Single-Viewpoint Catadioptric Image Formation").
//
// Mirror frame: the hyperboloid  z^2/a^2 - r^2/b^2 = 1  (upper sheet z > 0 is the mirror,
// cut at r <= rim), foci at (0, 0, +-c), c = sqrt(a^2 + b^2).
//
//            z                 robot frame: origin on the floor under the viewpoint,
//            |   F1 = viewpoint (0,0,c), at height h above the floor
//         \  |  /              x forward, y left, z up.
//          `-+-'  mirror (upper sheet, vertex at z = a)
//            |                 A world ray aimed at F1 hits the mirror and reflects
//            |                 into the pinhole at F2: the camera has one viewpoint.
//            o   F2 = pinhole (0,0,-c), camera looking up (+z)
//   ---------+--------- floor
//
// Camera: axes parallel to the robot's (x_c = x, y_c = y, z_c = up), so the image column
// grows with the robot's x and the row with its y: u = cx + f X/Z, v = cy + f Y/Z.
// (Seen from above, the omni image is therefore mirrored, as every catadioptric image is.)
//
// Ideal mounting: the unified sphere model (Geyer & Daniilidis 2000; Mei & Rives 2007)
// gives it in closed form. With d = 2c and the latus rectum 4p = 2 b^2 / a:
//   xi = d / sqrt(d^2 + 4 p^2),   gamma = f 2p / sqrt(d^2 + 4 p^2),
// and for a unit direction s from the viewpoint (robot axes)
//   pixel = (cx, cy) + gamma (s_x, s_y) / (xi - s_z).
// This is Mei's formula on the reflected vector (s_x, s_y, -s_z): a mirror image flips
// handedness, so no rotation maps one frame onto the other. A floor point at horizontal
// distance D lands at radius  rho = gamma D / (h + xi sqrt(D^2 + h^2)); the horizon
// (s_z = 0) at rho = gamma / xi.
//
// Non-ideal mounting (camera off the focus, mirror tilted, principal point offset) breaks
// the single viewpoint; the exact model traces each pixel's ray to the hyperboloid and
// reflects it about the surface normal. Projection then inverts that trace by Newton's
// method. With an ideal mounting both paths agree to rounding error.

#include <Eigen/Core>

#include <optional>

#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"

namespace omnipitch {

class OmniCamera : public CameraModel {
 public:
  /// Validates the spec (InputError naming the field).
  explicit OmniCamera(const MirrorSpec& spec);

  const MirrorSpec& spec() const { return spec_; }
  double xi() const { return xi_; }
  double gammaPx() const { return gamma_px_; }
  /// Image radius of the horizon, gamma / xi (ideal mounting).
  double horizonRadiusPx() const { return gamma_px_ / xi_; }
  /// Image radius of the mirror's rim (ideal mounting); nothing beyond it is the mirror.
  double rimRadiusPx() const override { return rim_radius_px_; }
  std::string kind() const override { return "hyperbolic"; }
  int width() const override { return spec_.width; }
  int height() const override { return spec_.height; }
  Eigen::Vector2d center() const override { return {spec_.cx, spec_.cy}; }
  Eigen::Vector3d viewpoint() const override { return {0.0, 0.0, spec_.viewpoint_height_m}; }
  bool isRadial() const override { return spec_.mounting.isIdeal(); }

  // Closed form of the ideal mounting; these ignore spec().mounting.
  /// Pixel of a point in the robot frame; none if it is not seen via the mirror or falls
  /// off the image.
  std::optional<Eigen::Vector2d> projectIdeal(const Eigen::Vector3d& p_in_robot) const;
  /// Unit direction from the viewpoint; none off the image or outside the rim.
  std::optional<Eigen::Vector3d> backProjectIdeal(const Eigen::Vector2d& pixel) const;
  /// Floor distance seen at image radius rho (metres); none at or beyond the horizon.
  std::optional<double> floorDistanceIdeal(double radius_px) const;
  /// Image radius of a floor point at horizontal distance `distance_m`.
  double floorRadiusIdeal(double distance_m) const;

  // Exact reflection on the hyperboloid; these honour spec().mounting.
  /// The world ray seen by a pixel: starts on the mirror; none off the image or the mirror.
  std::optional<Ray> backProjectExact(const Eigen::Vector2d& pixel) const;
  /// Pixel of a point (Newton iteration on backProjectExact); none if not seen.
  std::optional<Eigen::Vector2d> projectExact(const Eigen::Vector3d& p_in_robot) const;

  // The model in force: closed form for an ideal mounting, exact reflection otherwise.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_in_robot) const;
  /// For the ideal mounting the ray starts at the viewpoint.
  std::optional<Ray> backProject(const Eigen::Vector2d& pixel) const override;
  std::optional<Eigen::Vector2d> floorToPixel(const Eigen::Vector2d& p_on_floor) const override;

 private:
  /// Trace without the image and rim limits; none when the ray misses the upper sheet.
  std::optional<Ray> trace(const Eigen::Vector2d& pixel, double* mirror_radius_m) const;
  bool onMirror(double mirror_radius_m) const;

  MirrorSpec spec_;
  double c_;  // focal half-distance, metres
  double xi_;
  double gamma_px_;
  double rim_radius_px_;
  Eigen::Matrix3d robot_from_mirror_rotation_;  // the mirror's tilt
  Eigen::Vector3d pinhole_in_robot_;
};

}  // namespace omnipitch
