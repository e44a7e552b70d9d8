#pragma once
// The radial laws of real mirrors, a first guess at a calibration where there is none
// (`calib bootstrap`). Each maps a pixel's radius rho about the mirror's center to the floor
// distance it sees, with two scales and at most one shape:
//
//   d(rho) = A u(rho / B; s)        A: metres (the viewpoint's height), B: pixels
//
//   hyperbolic    u = tan(theta),  theta = atan x + asin(x s / sqrt(1 + x^2))
//                 the single-viewpoint mirror (omni_camera.hpp's rho = gamma sin(theta) /
//                 (cos(theta) + xi), theta the ray's angle from the nadir): s = xi in (0, 1),
//                 B = gamma, A = h; the horizon at x = 1 / s
//   equiangular   u = tan((1 + s) atan x)
//                 a pinhole over a mirror whose ray turns (1 + s) times the camera's angle
//                 (Chahl and Srinivasan's gain s); s = 1 is the parabola's law; the horizon
//                 at x = tan(pi / (2 (1 + s)))
//   tangent       u = tan x        d = a tan(b rho), a = A, b = 1 / B (a law teams fit to
//                 their mirrors); the horizon at x = pi / 2
//   cubic         u = x + s x^3    a low-degree polynomial, no horizon
//
// A scales every floor distance alike, so it bends no straight line: the edges' straightness
// fixes B and s, the field's size A.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

enum class RadialLawFamily { kHyperbolic, kEquiangular, kTangent, kCubic };

/// "hyperbolic", "equiangular", "tangent", "cubic"; parseRadialLawFamily throws InputError
/// for anything else.
const char* radialLawFamilyName(RadialLawFamily family);
RadialLawFamily parseRadialLawFamily(const std::string& name);
std::vector<RadialLawFamily> allRadialLawFamilies();
/// Whether the family's A is the viewpoint's height (every family but the cubic).
bool scaleIsHeight(RadialLawFamily family);

struct RadialLaw {
  RadialLawFamily family = RadialLawFamily::kHyperbolic;
  double scale_m = 1.0;   // A
  double scale_px = 1.0;  // B
  double shape = 0.0;     // s (unused by the tangent law)

  /// u(x): the floor distance per metre of A at x = rho / B; none at or beyond the horizon.
  std::optional<double> unitDistance(double x) const;
  /// d(rho), metres; none at or beyond the horizon.
  std::optional<double> distance(double radius_px) const;
  /// The horizon's radius, pixels; infinity for a law without one.
  double horizonPx() const;
  /// "hyperbolic s 0.400, B 412.3 px, A 0.750 m".
  std::string describe() const;

  /// The law as the radial polynomial every localizer reads: of `degree`, fitted on 400
  /// radii from 0 out to `reach_px` or where the law reaches `max_distance_m`, whichever is
  /// nearer. Throws InputError when the law does not grow over it.
  CalibrationFit toCalibration(const Eigen::Vector2d& center_px, double reach_px,
                               int degree = kDefaultCalibrationDegree,
                               double max_distance_m = kDefaultCalibrationDistanceM) const;
};

}  // namespace omnipitch
