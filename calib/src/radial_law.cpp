#include "omnipitch/calib/radial_law.hpp"

#include <cmath>
#include <limits>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/text.hpp"

namespace omnipitch {
namespace {

constexpr double kHalfPi = M_PI / 2;

// The angle from the nadir (radians) of the laws with a horizon at pi / 2.
std::optional<double> nadirAngle(RadialLawFamily family, double x, double s) {
  switch (family) {
    case RadialLawFamily::kHyperbolic:
      return std::atan(x) + std::asin(std::min(1.0, x * s / std::sqrt(1 + x * x)));
    case RadialLawFamily::kEquiangular:
      return (1 + s) * std::atan(x);
    case RadialLawFamily::kTangent:
      return x;
    case RadialLawFamily::kCubic:
      break;
  }
  return std::nullopt;
}

}  // namespace

const char* radialLawFamilyName(RadialLawFamily family) {
  switch (family) {
    case RadialLawFamily::kHyperbolic:
      return "hyperbolic";
    case RadialLawFamily::kEquiangular:
      return "equiangular";
    case RadialLawFamily::kTangent:
      return "tangent";
    case RadialLawFamily::kCubic:
      return "cubic";
  }
  return "?";
}

RadialLawFamily parseRadialLawFamily(const std::string& name) {
  for (const RadialLawFamily f : allRadialLawFamilies())
    if (name == radialLawFamilyName(f)) return f;
  throw InputError("'" + name +
                   "': expected a radial law: hyperbolic, equiangular, tangent or cubic");
}

bool scaleIsHeight(RadialLawFamily family) { return family != RadialLawFamily::kCubic; }

std::vector<RadialLawFamily> allRadialLawFamilies() {
  return {RadialLawFamily::kHyperbolic, RadialLawFamily::kEquiangular, RadialLawFamily::kTangent,
          RadialLawFamily::kCubic};
}

std::optional<double> RadialLaw::unitDistance(double x) const {
  if (!(x >= 0)) return std::nullopt;
  if (family == RadialLawFamily::kCubic) return x + shape * x * x * x;
  const double theta = *nadirAngle(family, x, shape);
  // The hyperbola's angle passes pi / 2 at x = 1 / s and its asin saturates beyond.
  if (!(theta < kHalfPi) || (family == RadialLawFamily::kHyperbolic && x * shape >= 1))
    return std::nullopt;
  return std::tan(theta);
}

std::optional<double> RadialLaw::distance(double radius_px) const {
  const std::optional<double> u = unitDistance(radius_px / scale_px);
  if (!u) return std::nullopt;
  return scale_m * *u;
}

double RadialLaw::horizonPx() const {
  switch (family) {
    case RadialLawFamily::kHyperbolic:
      return shape > 0 ? scale_px / shape : std::numeric_limits<double>::infinity();
    case RadialLawFamily::kEquiangular:
      return scale_px * std::tan(kHalfPi / (1 + shape));
    case RadialLawFamily::kTangent:
      return scale_px * kHalfPi;
    case RadialLawFamily::kCubic:
      break;
  }
  return std::numeric_limits<double>::infinity();
}

std::string RadialLaw::describe() const {
  const std::string s =
      family == RadialLawFamily::kTangent ? std::string() : printed(" s %.3f,", shape);
  return printed("%s%s B %.1f px, A %.3f m", radialLawFamilyName(family), s.c_str(), scale_px,
                 scale_m);
}

CalibrationFit RadialLaw::toCalibration(const Eigen::Vector2d& center_px, double reach_px,
                                        int degree, double max_distance_m) const {
  // The reach: where the law passes max_distance_m, found by bisection (it grows).
  double lo = 0, hi = std::min(reach_px, horizonPx());
  const auto within = [&](double rho) {
    const std::optional<double> d = distance(rho);
    return d && *d <= max_distance_m;
  };
  if (!within(hi)) {
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (within(mid) ? lo : hi) = mid;
    }
    hi = lo;
  }
  constexpr int kRadii = 400;
  std::vector<RadialSample> samples;
  double last = -1;
  for (int i = 0; i <= kRadii; ++i) {
    const double rho = hi * i / kRadii;
    const std::optional<double> d = distance(rho);
    if (!d || !(*d > last))
      throw InputError(describe() + ": does not grow out to " + printed("%.1f", rho) + " px");
    samples.push_back({rho, *d});
    last = *d;
  }
  if (!(hi > 10))
    throw InputError(describe() + printed(": reaches %.1f m within %.1f px", max_distance_m, hi));
  return fitRadialCalibration(samples, degree, center_px);
}

}  // namespace omnipitch
