#include "omnipitch/mirror/omni_camera.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnipitch {
namespace {

// Slack on the rim test so that a pixel exactly on the rim survives a round trip.
constexpr double kRimSlackPx = 1e-9;
// Newton iteration of the exact projection.
constexpr int kMaxNewtonIterations = 30;
constexpr double kNewtonStepPx = 1e-10;       // converged when a step is this small
constexpr double kJacobianStepPx = 1e-4;      // central differences of the angular residual
constexpr double kMaxAngularResidual = 1e-9;  // rad: the converged ray must hit the point

// Smallest t > 0 with o + t d on the upper sheet z > 0 of z^2/a^2 - r^2/b^2 = 1.
std::optional<double> intersectUpperSheet(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                          double a, double b) {
  const double ia2 = 1.0 / (a * a);
  const double ib2 = 1.0 / (b * b);
  const double qa = d.z() * d.z() * ia2 - (d.x() * d.x() + d.y() * d.y()) * ib2;
  const double qb = 2.0 * (o.z() * d.z() * ia2 - (o.x() * d.x() + o.y() * d.y()) * ib2);
  const double qc = o.z() * o.z() * ia2 - (o.x() * o.x() + o.y() * o.y()) * ib2 - 1.0;
  double roots[2];
  int n = 0;
  if (std::abs(qa) < 1e-14 * (std::abs(qb) + std::abs(qc))) {
    if (qb != 0.0) roots[n++] = -qc / qb;
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) return std::nullopt;
    // The numerically stable pair of roots.
    const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    roots[n++] = q / qa;
    if (q != 0.0) roots[n++] = qc / q;
  }
  std::optional<double> best;
  for (int i = 0; i < n; ++i) {
    const double t = roots[i];
    if (t > 0.0 && o.z() + t * d.z() > 0.0 && (!best || t < *best)) best = t;
  }
  return best;
}

}  // namespace

OmniCamera::OmniCamera(const MirrorSpec& spec) : spec_(spec) {
  spec_.check();
  const double a = spec_.a_m;
  const double b = spec_.b_m;
  c_ = std::hypot(a, b);
  const double d = 2.0 * c_;
  const double p = b * b / (2.0 * a);          // a quarter of the latus rectum 2 b^2 / a
  const double norm = std::hypot(d, 2.0 * p);  // sqrt(d^2 + 4 p^2)
  xi_ = d / norm;
  gamma_px_ = spec_.focal_px * 2.0 * p / norm;
  // The rim point (r, z) on the upper sheet, seen from the pinhole at (0, 0, -c).
  const double r = spec_.rim_radius_m;
  const double z = a * std::sqrt(1.0 + r * r / (b * b));
  rim_radius_px_ = spec_.focal_px * r / (z + c_);

  const Mounting& m = spec_.mounting;
  const Eigen::Vector3d tilt_axis(-std::sin(m.tilt_azimuth_rad), std::cos(m.tilt_azimuth_rad), 0.0);
  robot_from_mirror_rotation_ = Eigen::AngleAxisd(m.tilt_rad, tilt_axis).toRotationMatrix();
  pinhole_in_robot_ =
      Eigen::Vector3d(0.0, 0.0, spec_.viewpoint_height_m - 2.0 * c_) + m.camera_offset_m;
}

std::optional<Eigen::Vector2d> OmniCamera::projectIdeal(const Eigen::Vector3d& p_in_robot) const {
  const Eigen::Vector3d v = p_in_robot - viewpoint();
  const double n = v.norm();
  if (!(n > 0.0)) return std::nullopt;
  const Eigen::Vector3d s = v / n;
  const double denom = xi_ - s.z();
  if (!(denom > 0.0)) return std::nullopt;
  const Eigen::Vector2d offset = gamma_px_ * s.head<2>() / denom;
  if (offset.norm() > rim_radius_px_ + kRimSlackPx) return std::nullopt;
  const Eigen::Vector2d pixel = center() + offset;
  if (!inImage(pixel)) return std::nullopt;
  return pixel;
}

std::optional<Eigen::Vector3d> OmniCamera::backProjectIdeal(const Eigen::Vector2d& pixel) const {
  if (!inImage(pixel)) return std::nullopt;
  const Eigen::Vector2d m = (pixel - center()) / gamma_px_;
  if (m.norm() * gamma_px_ > rim_radius_px_ + kRimSlackPx) return std::nullopt;
  // Inverse of the unified model (Mei & Rives 2007, eq. 7).
  const double m2 = m.squaredNorm();
  const double eta = (xi_ + std::sqrt(1.0 + (1.0 - xi_ * xi_) * m2)) / (1.0 + m2);
  Eigen::Vector3d s(eta * m.x(), eta * m.y(), xi_ - eta);
  return s.normalized();
}

std::optional<double> OmniCamera::floorDistanceIdeal(double radius_px) const {
  if (!(radius_px >= 0.0)) return std::nullopt;
  const double m = radius_px / gamma_px_;
  const double eta = (xi_ + std::sqrt(1.0 + (1.0 - xi_ * xi_) * m * m)) / (1.0 + m * m);
  if (!(eta > xi_)) return std::nullopt;  // at or above the horizon
  return spec_.viewpoint_height_m * eta * m / (eta - xi_);
}

double OmniCamera::floorRadiusIdeal(double distance_m) const {
  const double h = spec_.viewpoint_height_m;
  return gamma_px_ * distance_m / (h + xi_ * std::hypot(distance_m, h));
}

std::optional<Ray> OmniCamera::trace(const Eigen::Vector2d& pixel, double* mirror_radius_m) const {
  const Mounting& m = spec_.mounting;
  const Eigen::Vector2d uv = (pixel - center() - m.principal_offset_px) / spec_.focal_px;
  const Eigen::Vector3d dir_in_robot = Eigen::Vector3d(uv.x(), uv.y(), 1.0).normalized();
  // Into the mirror frame: p_in_robot = R (p_in_mirror - F1) + viewpoint.
  const Eigen::Matrix3d& r = robot_from_mirror_rotation_;
  const Eigen::Vector3d f1(0.0, 0.0, c_);
  const Eigen::Vector3d o = r.transpose() * (pinhole_in_robot_ - viewpoint()) + f1;
  const Eigen::Vector3d d = r.transpose() * dir_in_robot;
  const std::optional<double> t = intersectUpperSheet(o, d, spec_.a_m, spec_.b_m);
  if (!t) return std::nullopt;
  const Eigen::Vector3d hit = o + *t * d;
  *mirror_radius_m = hit.head<2>().norm();
  // Normal of z^2/a^2 - r^2/b^2 = 1 is its gradient; the reflection does not care about its sign.
  const Eigen::Vector3d normal =
      Eigen::Vector3d(-hit.x() / (spec_.b_m * spec_.b_m), -hit.y() / (spec_.b_m * spec_.b_m),
                      hit.z() / (spec_.a_m * spec_.a_m))
          .normalized();
  const Eigen::Vector3d reflected = d - 2.0 * d.dot(normal) * normal;
  return Ray{r * (hit - f1) + viewpoint(), (r * reflected).normalized()};
}

bool OmniCamera::onMirror(double mirror_radius_m) const {
  return mirror_radius_m <= spec_.rim_radius_m * (1.0 + 1e-12);
}

std::optional<Ray> OmniCamera::backProjectExact(const Eigen::Vector2d& pixel) const {
  if (!inImage(pixel)) return std::nullopt;
  double mirror_radius_m = 0.0;
  std::optional<Ray> ray = trace(pixel, &mirror_radius_m);
  if (!ray || !onMirror(mirror_radius_m)) return std::nullopt;
  return ray;
}

std::optional<Eigen::Vector2d> OmniCamera::projectExact(const Eigen::Vector3d& p_in_robot) const {
  // Start from the closed form of the nominal mounting (without its image/rim limits),
  // then move the pixel until its reflected ray passes through the point.
  const Eigen::Vector3d v = p_in_robot - viewpoint();
  if (!(v.norm() > 0.0)) return std::nullopt;
  const Eigen::Vector3d s = v.normalized();
  if (!(xi_ - s.z() > 0.0)) return std::nullopt;
  Eigen::Vector2d q =
      center() + spec_.mounting.principal_offset_px + gamma_px_ * s.head<2>() / (xi_ - s.z());

  // Angular miss of the ray through pixel q: the part of the unit direction to the point
  // that is perpendicular to the ray (zero when the ray hits it).
  double radius = 0.0;
  const auto residual = [&](const Eigen::Vector2d& pixel) -> std::optional<Eigen::Vector3d> {
    const std::optional<Ray> ray = trace(pixel, &radius);
    if (!ray) return std::nullopt;
    const Eigen::Vector3d w = (p_in_robot - ray->origin).normalized();
    return w - w.dot(ray->direction) * ray->direction;
  };

  for (int it = 0; it < kMaxNewtonIterations; ++it) {
    const std::optional<Eigen::Vector3d> e = residual(q);
    if (!e) return std::nullopt;
    Eigen::Matrix<double, 3, 2> jac;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step[k] = kJacobianStepPx;
      const std::optional<Eigen::Vector3d> ep = residual(q + step);
      const std::optional<Eigen::Vector3d> em = residual(q - step);
      if (!ep || !em) return std::nullopt;
      jac.col(k) = (*ep - *em) / (2.0 * kJacobianStepPx);
    }
    const Eigen::Vector2d delta = jac.colPivHouseholderQr().solve(-*e);
    if (!delta.allFinite()) return std::nullopt;
    q += delta;
    if (delta.norm() < kNewtonStepPx) break;
  }

  double mirror_radius_m = 0.0;
  const std::optional<Ray> ray = trace(q, &mirror_radius_m);
  if (!ray || !onMirror(mirror_radius_m) || !inImage(q)) return std::nullopt;
  const Eigen::Vector3d w = p_in_robot - ray->origin;
  if (w.dot(ray->direction) <= 0.0) return std::nullopt;  // behind the mirror
  const Eigen::Vector3d wn = w.normalized();
  if ((wn - wn.dot(ray->direction) * ray->direction).norm() > kMaxAngularResidual) {
    return std::nullopt;  // did not converge
  }
  return q;
}

std::optional<Eigen::Vector2d> OmniCamera::project(const Eigen::Vector3d& p_in_robot) const {
  return spec_.mounting.isIdeal() ? projectIdeal(p_in_robot) : projectExact(p_in_robot);
}

std::optional<Ray> OmniCamera::backProject(const Eigen::Vector2d& pixel) const {
  if (!spec_.mounting.isIdeal()) return backProjectExact(pixel);
  const std::optional<Eigen::Vector3d> s = backProjectIdeal(pixel);
  if (!s) return std::nullopt;
  return Ray{viewpoint(), *s};
}

std::optional<Eigen::Vector2d> OmniCamera::floorToPixel(const Eigen::Vector2d& p_on_floor) const {
  return project(Eigen::Vector3d(p_on_floor.x(), p_on_floor.y(), 0.0));
}

}  // namespace omnipitch
