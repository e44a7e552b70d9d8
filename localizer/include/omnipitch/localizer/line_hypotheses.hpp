#pragma once
// Pose hypotheses from the straight lines alone, an extension of the paper for where its
// center circle fails: a circle beyond about 8 m spans a handful of pixels at the rim of
// the mirror, and a robot may hide it. The principal orientation fixes the heading up to
// quarter turns; at a heading, a seen segment that follows the field's x axis lies on one
// of the model's lines along x (touch lines, the boxes' sides), which fixes the robot's
// y and bounds its x to where the segment fits within that line:
//
//        t_y                     a seen piece of line along x at y_seen, from x0 to x1,
//         |  ===========         on the model line y = Y from X0 to X1, votes for
//         |                      t_y = Y - y_seen and t_x in [X0 - x0, X1 - x1]:
//         +------------ t_x      a horizontal strip in a vote over (t_x, t_y).
//
// Segments along y vote vertical strips the same way; where the strips cross, the vote
// peaks. Votes are weighted by length; the best peaks at each of the two distinct headings
// (a half turn more gives the center-symmetric twin) make the hypotheses, and the model fit
// (model_fit.hpp) chooses.

#include <vector>

#include "omnipitch/field/field_model.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/hough_filter.hpp"
#include "omnipitch/localizer/principal_angles.hpp"

namespace omnipitch {

struct LineHypothesisOptions {
  double angle_tolerance_deg = 4.0;  // a segment follows an axis this closely
  double bin_m = 0.2;                // vote cells, both axes (the model fit refines)
  double match_m = 0.25;             // a strip is this much wider on either side
  int peaks_per_heading = 4;         // hypotheses per heading
  double min_peak_separation_m = 0.5;

  void check() const;
};

/// Poses (field_from_robot) to try; empty without a principal angle.
std::vector<Pose2> lineHypotheses(const std::vector<HoughSegment>& kept,
                                  const PrincipalAngles& principal, const FieldModel& model,
                                  const LineHypothesisOptions& options);

}  // namespace omnipitch
