#include "omnipitch/localizer/line_segments.hpp"

#include <sstream>

#include "omnipitch/common/error.hpp"

namespace omnipitch {
namespace {

Eigen::Vector2d toEigen(const cv::Point& p) { return {double(p.x), double(p.y)}; }

// Splits points[first..last] until every point is within `tol` of its piece's chord;
// appends the pieces' index ranges in order.
void split(const std::vector<cv::Point>& points, int first, int last, double tol,
           std::vector<std::pair<int, int>>& pieces) {
  const Eigen::Vector2d a = toEigen(points[static_cast<std::size_t>(first)]);
  const Eigen::Vector2d b = toEigen(points[static_cast<std::size_t>(last)]);
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
  int worst = -1;
  double worst_d = tol;
  for (int i = first + 1; i < last; ++i) {
    const Eigen::Vector2d ap = toEigen(points[static_cast<std::size_t>(i)]) - a;
    const double d = len > 0 ? std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / len : ap.norm();
    if (d > worst_d) {
      worst_d = d;
      worst = i;
    }
  }
  if (worst < 0) {
    pieces.emplace_back(first, last);
    return;
  }
  split(points, first, worst, tol, pieces);
  split(points, worst, last, tol, pieces);
}

}  // namespace

void LineSegmentOptions::check() const {
  std::ostringstream s;
  if (!(max_deviation_px > 0.0))
    s << "segment option 'max_deviation_px' = " << max_deviation_px << ": expected > 0";
  else if (!(min_length_px >= 0.0))
    s << "segment option 'min_length_px' = " << min_length_px << ": expected >= 0";
  if (!s.str().empty()) throw InputError(s.str());
}

LineSegments segmentChains(const EdgeChains& chains, const LineSegmentOptions& options) {
  options.check();
  LineSegments out;
  std::vector<std::pair<int, int>> pieces;
  for (std::size_t c = 0; c < chains.chains.size(); ++c) {
    const std::vector<cv::Point>& pts = chains.chains[c].points;
    if (pts.size() < 2) continue;
    pieces.clear();
    if (chains.chains[c].closed && pts.size() > 3) {
      // A closed curve: cut it at its middle first, so that the chord is not degenerate.
      const int mid = static_cast<int>(pts.size() / 2);
      split(pts, 0, mid, options.max_deviation_px, pieces);
      split(pts, mid, static_cast<int>(pts.size()) - 1, options.max_deviation_px, pieces);
    } else {
      split(pts, 0, static_cast<int>(pts.size()) - 1, options.max_deviation_px, pieces);
    }
    for (const auto& [first, last] : pieces) {
      ImageSegment s{toEigen(pts[static_cast<std::size_t>(first)]),
                     toEigen(pts[static_cast<std::size_t>(last)]), static_cast<int>(c), first,
                     last};
      if ((s.b_px - s.a_px).norm() < options.min_length_px) {
        ++out.dropped_short;
        continue;
      }
      out.segments.push_back(s);
    }
  }
  return out;
}

}  // namespace omnipitch
