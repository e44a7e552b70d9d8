#pragma once
// A camera under any mirror of revolution, by exact reflection on the mirror's profile:
// what most teams' mirrors are (few are hyperbolic), and what a mirror designer compares.
//
// The mirror's axis is vertical, over the robot frame's origin. Its profile h(r) is the
// surface's height above its vertex (its lowest point, on the axis) at distance r from the
// axis, h(0) = 0, rising outwards: the mirror bulges down towards the camera. Shapes:
//   hyperbolic    h = a sqrt(1 + r^2/b^2) - a; with the pinhole at its outer focus
//                 (vertex_distance_m = a + sqrt(a^2 + b^2)) a single viewpoint (omni_camera.hpp)
//   parabolic     h = r^2 / (2 p); with an orthographic camera a single viewpoint at its
//                 focus, p / 2 above the vertex (Nayar 1997)
//   spherical     h = R - sqrt(R^2 - r^2)
//   conical       h = r / tan(half_angle): the surface meets the axis at half_angle
//   equiangular   r_p(t) = r0 cos(k t)^(-1/k), k = (1 + gain) / 2, in polar coordinates about
//                 the pinhole (t from the axis, r0 = vertex_distance_m; Chahl & Srinivasan
//                 1997): a ray leaving the pinhole at angle t leaves the mirror at gain * t
//                 from the downward vertical
//   constant_resolution  designed so that the floor distance grows by metres_per_px with
//                 every pixel of image radius: the profile integrated from the law of
//                 reflection (its slope at each point sends the camera's ray to the floor
//                 point it must see)
//   table         h(r) given as rows [r, h] (from r = 0, h = 0), cubic between the rows
// Profiles without a closed form are held as a table of (r, h, dh/dr) at 4096 rows,
// cubic (Hermite) between them: 1e-12 m off their definition.
//
// The camera: a pinhole looking up (perspective: pixel = center + focal_px tan(t) along the
// azimuth) or an orthographic one (pixel = center + px_per_m r). A pixel's ray meets the
// profile where r = tan(t) (d + h(r)), d the vertex distance (Newton's steps inside a
// bisection bracket, to 1e-15 m), and reflects about the surface's normal. Nothing assumes
// a single viewpoint: the ray starts on the mirror.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "omnipitch/mirror/camera_model.hpp"

namespace omnipitch {

struct MirrorProfileSpec {
  std::string shape;                  // one of the shapes above
  double a_m = 0, b_m = 0;            // hyperbolic
  double p_m = 0;                     // parabolic
  double radius_m = 0;                // spherical
  double half_angle_rad = 0;          // conical
  double gain = 0;                    // equiangular
  double metres_per_px = 0;           // constant_resolution
  std::vector<Eigen::Vector2d> rows;  // table: (r, h), metres
};

struct ProfileCameraSpec {
  std::string name;
  MirrorProfileSpec profile;
  double rim_radius_m = 0;     // the mirror's outer edge, from its axis
  double vertex_height_m = 0;  // the mirror's vertex above the floor
  bool orthographic = false;
  double vertex_distance_m = 0;  // perspective: from the pinhole up to the vertex
  double focal_px = 0;           // perspective
  double px_per_m = 0;           // orthographic: image pixels per metre across the axis
  double cx = 0, cy = 0;         // the image of the axis
  int width = 0, height = 0;

  /// Throws InputError naming the first bad field and its value.
  void check() const;
};

/// Strict JSON (scenes/cameras/README.md): unknown keys and bad values throw SpecError
/// naming `source` and the field.
ProfileCameraSpec profileCameraSpecFromJson(const nlohmann::json& json, const std::string& source);
nlohmann::json toJson(const ProfileCameraSpec& spec);

/// The profile as the camera traces it: height and slope at a distance from the axis.
class MirrorProfile {
 public:
  /// `spec` whole: a designed shape needs the camera's geometry.
  explicit MirrorProfile(const ProfileCameraSpec& spec);
  double height(double r) const;
  double slope(double r) const;

 private:
  MirrorProfileSpec spec_;
  // The table's rows (empty for a closed form).
  std::vector<double> r_, h_, dh_;
};

class ProfileCamera : public CameraModel {
 public:
  /// Validates the spec (InputError naming the field).
  explicit ProfileCamera(const ProfileCameraSpec& spec);

  const ProfileCameraSpec& spec() const { return spec_; }
  const MirrorProfile& profile() const { return profile_; }
  std::string kind() const override { return "profile"; }
  int width() const override { return spec_.width; }
  int height() const override { return spec_.height; }
  Eigen::Vector2d center() const override { return {spec_.cx, spec_.cy}; }
  Eigen::Vector3d viewpoint() const override { return viewpoint_; }
  double rimRadiusPx() const override { return rim_radius_px_; }
  bool isRadial() const override { return true; }
  std::optional<Ray> backProject(const Eigen::Vector2d& pixel) const override;

  /// The trace in the mirror's vertical plane at image radius `radius_px`: where the ray
  /// meets the mirror (r from the axis, z above the floor) and where it goes (unit, r and
  /// z components); none beyond the rim.
  struct Trace {
    double r, z, dir_r, dir_z;
  };
  std::optional<Trace> trace(double radius_px) const;

 private:
  ProfileCameraSpec spec_;
  MirrorProfile profile_;
  double rim_radius_px_ = 0;
  Eigen::Vector3d viewpoint_ = Eigen::Vector3d::Zero();
};

}  // namespace omnipitch
