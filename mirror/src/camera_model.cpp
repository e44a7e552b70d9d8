#include "omnipitch/mirror/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnipitch {
namespace {

// floorToPixel's search: a scan in steps this long finds where the floor distance passes
// the point's, bisection then narrows it to the tolerance.
constexpr double kScanStepPx = 2.0;
constexpr double kRadiusTolerancePx = 1e-10;

}  // namespace

double CameraModel::seenRadiusPx() const {
  return std::min(rimRadiusPx(), std::hypot(width(), height()));
}

bool CameraModel::inImage(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.x() <= width() - 0.5 && pixel.y() >= -0.5 &&
         pixel.y() <= height() - 0.5;
}

std::optional<Eigen::Vector2d> CameraModel::pixelToFloor(const Eigen::Vector2d& pixel) const {
  const std::optional<Ray> ray = backProject(pixel);
  if (!ray || !(ray->direction.z() < 0.0)) return std::nullopt;
  const double t = -ray->origin.z() / ray->direction.z();
  return (ray->origin + t * ray->direction).head<2>();
}

std::optional<Eigen::Vector2d> CameraModel::floorToPixel(const Eigen::Vector2d& p_on_floor) const {
  const double target = p_on_floor.norm();
  if (!(target > 0.0) || !std::isfinite(target)) return std::nullopt;
  const Eigen::Vector2d dir = p_on_floor / target;
  // The floor distance at a radius along the point's azimuth; infinity where the pixel
  // sees no floor beyond the part it has started to see (above the horizon, off the rim).
  bool seen_any = false;
  const auto distanceAt = [&](double rho) {
    const std::optional<Eigen::Vector2d> f = pixelToFloor(center() + rho * dir);
    if (!f) return seen_any ? std::numeric_limits<double>::infinity() : -1.0;
    seen_any = true;
    return f->norm();
  };
  const double reach = seenRadiusPx() + 1.0;
  double lo = 0.0, d_lo = distanceAt(0.0);
  for (double rho = kScanStepPx; lo < reach; rho += kScanStepPx) {
    const double hi = std::min(rho, reach);
    const double d_hi = distanceAt(hi);
    if (d_lo >= 0.0 && d_lo <= target && d_hi >= target) {
      double a = lo, b = hi;
      while (b - a > kRadiusTolerancePx) {
        const double mid = 0.5 * (a + b);
        const double d_mid = distanceAt(mid);
        (d_mid >= 0.0 && d_mid < target ? a : b) = mid;
      }
      const double rho_hit = 0.5 * (a + b);
      const std::optional<Eigen::Vector2d> f = pixelToFloor(center() + rho_hit * dir);
      // A floor that jumps (the edge of what is seen) has no pixel for the distances
      // it skips.
      if (!f || std::abs(f->norm() - target) > 1e-6 * std::max(1.0, target)) return std::nullopt;
      return center() + rho_hit * dir;
    }
    lo = hi;
    d_lo = d_hi;
    if (std::isinf(d_lo)) return std::nullopt;
  }
  return std::nullopt;
}

std::optional<GroundResolution> CameraModel::groundResolution(double distance_m) const {
  constexpr int kAzimuths = 36;
  const double step = std::max(1e-4, 1e-4 * distance_m);  // metres, central differences
  double radial = 0.0;
  double tangential = 0.0;
  for (int k = 0; k < kAzimuths; ++k) {
    const double phi = 2.0 * M_PI * k / kAzimuths;
    const Eigen::Vector2d e_r(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d e_t(-e_r.y(), e_r.x());
    const Eigen::Vector2d p = distance_m * e_r;
    const auto rp = floorToPixel(p + step * e_r), rm = floorToPixel(p - step * e_r);
    const auto tp = floorToPixel(p + step * e_t), tm = floorToPixel(p - step * e_t);
    if (!rp || !rm || !tp || !tm) return std::nullopt;
    // Metres per pixel along each direction, then centimetres.
    radial += 100.0 * 2.0 * step / (*rp - *rm).norm();
    tangential += 100.0 * 2.0 * step / (*tp - *tm).norm();
  }
  return GroundResolution{radial / kAzimuths, tangential / kAzimuths};
}

double CameraModel::floorRangeM() const {
  constexpr int kAzimuths = 72;
  // Beyond this the search treats the floor as seen to the horizon.
  constexpr double kFarM = 1e4;
  double range = kFarM;
  for (int k = 0; k < kAzimuths; ++k) {
    const double phi = 2.0 * M_PI * k / kAzimuths;
    const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
    // Bisection on the floor distance: seen at lo, not seen at hi.
    double lo = 0.0;
    double hi = kFarM;
    if (floorToPixel(hi * dir)) continue;
    for (int it = 0; it < 100 && hi - lo > 1e-6 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (floorToPixel(mid * dir) ? lo : hi) = mid;
    }
    range = std::min(range, lo);
  }
  return range >= kFarM ? std::numeric_limits<double>::infinity() : range;
}

double CameraModel::viewpointSpreadM() const {
  const Eigen::Vector3d v = viewpoint();
  double spread = 0.0;
  for (double rho = 0.0; rho <= seenRadiusPx(); rho += 1.0) {
    const std::optional<Ray> ray = backProject(center() + Eigen::Vector2d(rho, 0.0));
    if (!ray || !(ray->direction.z() < 0.0)) continue;
    const Eigen::Vector3d w = v - ray->origin;
    spread = std::max(spread, (w - w.dot(ray->direction) * ray->direction).norm());
  }
  return spread;
}

}  // namespace omnipitch
