#pragma once
// Stage 2 (paper Sec. III-B): every edge chain is cut into straight segments by recursive
// splitting at the point farthest from the chord (Ramer-Douglas-Peucker) until no point
// deviates more than `max_deviation_px`; segments shorter than `min_length_px` are
// dropped. Segments keep chain order: neighbours on an edge curve are neighbours in the
// list, which the center-circle stage relies on.

#include <Eigen/Core>

#include <vector>

#include "omnipitch/localizer/edge_chains.hpp"

namespace omnipitch {

struct LineSegmentOptions {
  double max_deviation_px = 1.5;  // largest distance of a chain point from its segment
  double min_length_px = 6.0;     // shorter segments are dropped

  void check() const;
};

struct ImageSegment {
  Eigen::Vector2d a_px;  // end points, pixels (chain order: a comes first)
  Eigen::Vector2d b_px;
  int chain = 0;  // index into EdgeChains::chains
  int first = 0;  // the chain points [first, last] it covers
  int last = 0;
};

struct LineSegments {
  std::vector<ImageSegment> segments;
  int dropped_short = 0;  // diagnostics
};

LineSegments segmentChains(const EdgeChains& chains, const LineSegmentOptions& options);

}  // namespace omnipitch
