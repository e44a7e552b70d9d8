#pragma once
// The physical parameters of an omnidirectional camera: a hyperbolic mirror above a
// pinhole camera that looks up into it (scenes/mirrors/*.json). See omni_camera.hpp for
// the geometry these numbers define.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>

namespace omnipitch {

/// How the real mounting departs from the ideal one (camera pinhole exactly at the outer
/// focus, mirror axis vertical, principal point on the mirror axis). All zero = ideal.
struct Mounting {
  Eigen::Vector3d camera_offset_m =
      Eigen::Vector3d::Zero();    // pinhole minus outer focus, robot axes
  double tilt_rad = 0.0;          // angle of the mirror axis from vertical, about the viewpoint
  double tilt_azimuth_rad = 0.0;  // direction (robot frame, 0 = +x) the axis top leans to
  Eigen::Vector2d principal_offset_px = Eigen::Vector2d::Zero();  // true principal point - (cx, cy)

  bool isIdeal() const;
};

/// The largest image side a mirror spec may give (scenes/README.md).
constexpr int kMaxImageSidePx = 16384;

struct MirrorSpec {
  std::string name;
  double a_m = 0.0;                 // hyperboloid z^2/a^2 - r^2/b^2 = 1: semi-axis along z
  double b_m = 0.0;                 // ... and across it
  double rim_radius_m = 0.0;        // radius of the mirror's outer edge (from its axis)
  double viewpoint_height_m = 0.0;  // inner focus (the effective viewpoint) above the floor
  double focal_px = 0.0;            // pinhole focal length, pixels
  double cx = 0.0;                  // image of the mirror axis (ideal mounting), pixels
  double cy = 0.0;
  int width = 0;  // image size, pixels
  int height = 0;
  Mounting mounting;

  /// Throws InputError naming the first bad field and its value.
  void check() const;
};

/// Builds a MirrorSpec from JSON; unknown keys and bad values throw SpecError naming
/// `source` and the field. Mounting keys are optional (default: ideal).
MirrorSpec mirrorSpecFromJson(const nlohmann::json& json, const std::string& source);
MirrorSpec loadMirrorSpec(const std::string& path);
nlohmann::json toJson(const MirrorSpec& spec);

}  // namespace omnipitch
