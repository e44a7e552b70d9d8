#include "omnipitch/localizer/hough_filter.hpp"

#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"

namespace omnipitch {

void HoughFilterOptions::check() const {
  std::ostringstream s;
  if (!(max_range_m > 0))
    s << "'max_range_m' = " << max_range_m << ": expected > 0";
  else if (!(min_length_m >= 0))
    s << "'min_length_m' = " << min_length_m << ": expected >= 0";
  else if (!(max_length_m > min_length_m))
    s << "'max_length_m' = " << max_length_m << ": expected > min_length_m";
  else if (!(min_line_distance_m >= 0))
    s << "'min_line_distance_m' = " << min_line_distance_m << ": expected >= 0";
  if (!s.str().empty()) throw InputError("Hough filter option " + s.str());
}

HoughSegment houghParameters(const FloorSegment& segment) {
  const Eigen::Vector2d d = segment.b_m - segment.a_m;
  const double length = d.norm();
  double angle = std::atan2(d.y(), d.x());
  if (angle < 0) angle += M_PI;
  if (angle >= M_PI) angle -= M_PI;
  // Distance of the infinite line from the origin: |a x d| / |d|.
  const double distance = length > 0
                              ? std::abs(segment.a_m.x() * d.y() - segment.a_m.y() * d.x()) / length
                              : segment.a_m.norm();
  return {segment, angle, distance, length};
}

HoughSegments filterSegments(const RectifiedSegments& segments, const HoughFilterOptions& options) {
  options.check();
  HoughSegments out;
  for (const FloorSegment& f : segments.segments) {
    const HoughSegment h = houghParameters(f);
    if (f.a_m.norm() > options.max_range_m || f.b_m.norm() > options.max_range_m) {
      out.rejected.emplace_back(h, HoughRejection::kOutOfRange);
    } else if (h.length_m < options.min_length_m) {
      out.rejected.emplace_back(h, HoughRejection::kTooShort);
    } else if (h.length_m > options.max_length_m) {
      out.rejected.emplace_back(h, HoughRejection::kTooLong);
    } else if (h.distance_m < options.min_line_distance_m) {
      out.rejected.emplace_back(h, HoughRejection::kThroughRobot);
    } else {
      out.kept.push_back(h);
    }
  }
  return out;
}

}  // namespace omnipitch
