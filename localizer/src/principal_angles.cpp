#include "omnipitch/localizer/principal_angles.hpp"

#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {

void PrincipalAngleOptions::check() const {
  std::ostringstream s;
  if (!(bin_deg > 0.0 && bin_deg <= 15.0))
    s << "'bin_deg' = " << bin_deg << ": expected (0, 15]";
  else if (min_segments < 1)
    s << "'min_segments' = " << min_segments << ": expected >= 1";
  else if (!(min_support_m >= 0.0))
    s << "'min_support_m' = " << min_support_m << ": expected >= 0";
  if (!s.str().empty()) throw InputError("principal angle option " + s.str());
}

PrincipalAngles findPrincipalAngles(const std::vector<HoughSegment>& segments,
                                    const PrincipalAngleOptions& options) {
  options.check();
  constexpr double kQuarter = M_PI / 2;
  const double bin = options.bin_deg * kRadPerDeg;
  const int n = static_cast<int>(std::round(90.0 / options.bin_deg));
  PrincipalAngles out;
  out.histogram.assign(static_cast<std::size_t>(n), 0.0);
  const auto folded = [&](double a) { return std::fmod(a, kQuarter); };  // angles are in [0, pi)
  for (const HoughSegment& s : segments) {
    const int k = std::min(n - 1, static_cast<int>(folded(s.angle_rad) / bin));
    out.histogram[static_cast<std::size_t>(k)] += s.length_m;
  }
  int best = -1;
  double best_score = 0.0;
  for (int k = 0; k < n; ++k) {
    const double score = out.histogram[static_cast<std::size_t>((k + n - 1) % n)] +
                         out.histogram[static_cast<std::size_t>(k)] +
                         out.histogram[static_cast<std::size_t>((k + 1) % n)];
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  if (best < 0) return out;

  // Circular mean on the 90-degree circle (angles times 4) of the segments near the winner.
  const double center = (best + 0.5) * bin;
  double sx = 0.0, sy = 0.0;
  for (const HoughSegment& s : segments) {
    double d = folded(s.angle_rad) - center;
    d -= kQuarter * std::round(d / kQuarter);
    if (std::abs(d) > 1.5 * bin) continue;
    sx += s.length_m * std::cos(4.0 * folded(s.angle_rad));
    sy += s.length_m * std::sin(4.0 * folded(s.angle_rad));
    ++out.supporting_segments;
    out.supporting_length_m += s.length_m;
  }
  double mean = std::atan2(sy, sx) / 4.0;
  if (mean < 0) mean += kQuarter;
  out.angle_rad = std::fmod(mean, kQuarter);
  out.ok = out.supporting_segments >= options.min_segments &&
           out.supporting_length_m >= options.min_support_m;
  return out;
}

}  // namespace omnipitch
