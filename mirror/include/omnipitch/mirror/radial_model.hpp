#pragma once
// The radial model every calibration shares, in one place: RadialCalibration evaluates it,
// the center fit and calib refine fit it with its derivatives.
//
//   D(x) = sum_k c_k x^k,   x = rho / s        the floor distance (metres) at the pixel
//                                              radius rho; s is the calibration's reach
//                                              (max_radius_px), so that x lies in [0, 1]
//   v = D(rho) (p - c) / rho                   the untilted floor point (robot frame) of
//                                              the pixel p about the center c
//   q = tilt(v) = -h (w_x, w_y) / w_z,         the tilted one: the viewpoint at height h
//       w = R (v_x, v_y, -h),                  looks along the ray to v turned by
//       R = Rx(about_x) Ry(about_y)            R (tiltRotation); none where w_z >= 0 (the
//                                              turned ray misses the floor)
//
// The polynomial is templated on the scalar so that a solver can differentiate it
// (automatic derivatives); its slope and the tilt's Jacobians are written out for the
// hand-derived fits and checked against finite differences in tests/mirror/.

#include <Eigen/Core>

#include <cstddef>
#include <optional>

namespace omnipitch {

/// D(x) and its derivative dD/dx (per unit of x, not per pixel).
template <typename T>
struct RadialValue {
  T value;
  T slope;
};

/// The polynomial with coefficients `c` (lowest power first, any container with size()
/// and operator[]) at `x`, by Horner's rule, with its derivative.
template <typename T, typename Coefficients>
RadialValue<T> radialPolynomial(const Coefficients& c, const T& x) {
  T value(0), slope(0);
  for (std::size_t k = static_cast<std::size_t>(c.size()); k-- > 0;) {
    slope = slope * x + value;
    value = value * x + T(c[k]);
  }
  return {value, slope};
}

/// The rotation of a view tilt: about x after about y, R = Rx(about_x) Ry(about_y).
Eigen::Matrix3d tiltRotation(double about_x_rad, double about_y_rad);

/// The tilted floor point q of the untilted one `v` (see above); none where the turned
/// ray misses the floor. `rotation` is tiltRotation's.
std::optional<Eigen::Vector2d> tiltFloorPoint(const Eigen::Vector2d& v, double height_m,
                                              const Eigen::Matrix3d& rotation);

/// The tilt's map at `v` with its derivatives by v and by the two angles.
struct TiltMap {
  bool ok = false;  // false where the turned ray misses the floor
  Eigen::Vector2d q{0, 0};
  Eigen::Matrix2d dq_dv = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d dq_dangles = Eigen::Matrix2d::Zero();  // columns: about x, about y
};
/// `height_m` <= 0: no tilt, the identity.
TiltMap tiltMap(const Eigen::Vector2d& v, double height_m, double about_x_rad, double about_y_rad);

}  // namespace omnipitch
