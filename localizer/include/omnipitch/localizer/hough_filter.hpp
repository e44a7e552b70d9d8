#pragma once
// Stage 4 (paper Sec. III-D): the Hough parameters of every rectified segment — the
// orientation of its line and the line's distance from the robot — and the paper's noise
// removal. Edges that do not lie on the floor (robots, goal posts, clutter) rectify into
// long segments that point at the robot, so segments whose line passes near the robot
// are dropped, as are those beyond the camera's useful range and those too short or too
// long to be a piece of a field line.
//
//        y
//        |   / segment
//        |  /
//        | / <- distance: the line's distance from the robot (origin)
//        |/ angle: the line's direction, modulo pi
//   -----+----------- x  (robot frame)

#include <Eigen/Core>

#include <vector>

#include "omnipitch/localizer/rectification.hpp"

namespace omnipitch {

struct HoughFilterOptions {
  double max_range_m = 14.0;         // both end points within this distance of the robot
  double min_length_m = 0.08;        // shorter segments carry no direction
  double max_length_m = 2.5;         // longer ones are radial streaks of off-floor edges
  double min_line_distance_m = 0.3;  // lines passing nearer the robot are radial streaks

  void check() const;
};

struct HoughSegment {
  FloorSegment floor;
  double angle_rad;   // direction of the line, in [0, pi)
  double distance_m;  // distance of the line from the robot, >= 0
  double length_m;
};

enum class HoughRejection { kOutOfRange, kTooShort, kTooLong, kThroughRobot };

struct HoughSegments {
  std::vector<HoughSegment> kept;                                 // in chain order
  std::vector<std::pair<HoughSegment, HoughRejection>> rejected;  // diagnostics and plots
};

/// The Hough parameters of one floor segment.
HoughSegment houghParameters(const FloorSegment& segment);

HoughSegments filterSegments(const RectifiedSegments& segments, const HoughFilterOptions& options);

}  // namespace omnipitch
