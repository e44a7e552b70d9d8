#pragma once
// Stage 5 (paper Sec. III-D): the two perpendicular principal orientations of the field
// in the robot frame, by counting segment orientations in bins modulo 90 degrees (a bin
// and the bin perpendicular to it count together, as in the paper). Which of the two is
// the field's x axis is left to the center-line stage.
//
// Departures from the paper, for accuracy: a segment votes with its length rather than
// once (short segments of arcs and noise weigh less than long pieces of straight lines),
// the winning bin's score includes its two neighbours (an orientation near a bin border
// is not split), and the result is the length-weighted circular mean of the segments
// within one bin of the winner instead of the bin's center.

#include <vector>

#include "omnipitch/localizer/hough_filter.hpp"

namespace omnipitch {

struct PrincipalAngleOptions {
  double bin_deg = 1.0;        // bin width, degrees
  int min_segments = 4;        // fewer supporting segments: no principal angle
  double min_support_m = 0.5;  // nor with less supporting length, metres

  void check() const;
};

struct PrincipalAngles {
  bool ok = false;
  double angle_rad = 0.0;       // in [0, pi/2): one principal direction; the other is +pi/2
  int supporting_segments = 0;  // segments within one bin of it
  double supporting_length_m = 0.0;
  std::vector<double> histogram;  // length per bin over [0, 90) degrees, for plots
};

PrincipalAngles findPrincipalAngles(const std::vector<HoughSegment>& segments,
                                    const PrincipalAngleOptions& options);

}  // namespace omnipitch
