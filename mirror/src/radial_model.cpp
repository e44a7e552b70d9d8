#include "omnipitch/mirror/radial_model.hpp"

#include <Eigen/Geometry>

namespace omnipitch {

Eigen::Matrix3d tiltRotation(double about_x_rad, double about_y_rad) {
  return (Eigen::AngleAxisd(about_x_rad, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(about_y_rad, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

std::optional<Eigen::Vector2d> tiltFloorPoint(const Eigen::Vector2d& v, double height_m,
                                              const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d w = rotation * Eigen::Vector3d(v.x(), v.y(), -height_m);
  if (!(w.z() < 0.0)) return std::nullopt;
  return Eigen::Vector2d(-height_m * w.x() / w.z(), -height_m * w.y() / w.z());
}

TiltMap tiltMap(const Eigen::Vector2d& v, double height_m, double about_x_rad, double about_y_rad) {
  TiltMap t;
  if (height_m <= 0) {  // no tilt
    t.ok = true;
    t.q = v;
    return t;
  }
  const Eigen::Matrix3d x_turn =
      Eigen::AngleAxisd(about_x_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d y_turn =
      Eigen::AngleAxisd(about_y_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d v3(v.x(), v.y(), -height_m);
  const Eigen::Vector3d w = x_turn * y_turn * v3;
  if (!(w.z() < 0)) return t;
  // q = -h (w_x, w_y) / w_z, differentiated by w.
  Eigen::Matrix<double, 2, 3> dq_dw;
  dq_dw << -height_m / w.z(), 0, height_m * w.x() / (w.z() * w.z()), 0, -height_m / w.z(),
      height_m * w.y() / (w.z() * w.z());
  Eigen::Matrix3d kx, ky;  // the generators: d/da exp(a K) = exp(a K) K
  kx << 0, 0, 0, 0, 0, -1, 0, 1, 0;
  ky << 0, 0, 1, 0, 0, 0, -1, 0, 0;
  t.ok = true;
  t.q = Eigen::Vector2d(-height_m * w.x() / w.z(), -height_m * w.y() / w.z());
  t.dq_dv = dq_dw * (x_turn * y_turn).leftCols<2>();
  t.dq_dangles.col(0) = dq_dw * (x_turn * kx * y_turn * v3);
  t.dq_dangles.col(1) = dq_dw * (x_turn * y_turn * ky * v3);
  return t;
}

}  // namespace omnipitch
