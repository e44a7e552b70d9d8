#pragma once
// Scoring any localizer: poses another program produced from `render`'s frames, against
// the truth `render` wrote, into the same summary.json, report.md and plots as `eval`.
//
// truth.csv: `render`'s, the header frame,x_m,y_m,theta_deg,circle_visible.
// The estimates: CSV with a header naming the columns x_m, y_m, theta_deg (degrees,
// field_from_robot) and either frame (the frame's index) or image (a file name whose stem
// ends in the frame's index, as render's frame_000123.png; omnipitch localize and track
// write such files); other columns are ignored. An empty x_m is a frame without a pose.
// A frame of the truth without an estimate is a failure; an estimate of a frame the truth
// does not have, or a frame given twice, is an error.

#include <string>

#include "omnipitch/harness/evaluation.hpp"

namespace omnipitch {

struct ScoreOptions {
  std::string truth_csv, estimates_csv;
  bool folded = false;  // fold over the center symmetry, as eval does; default the pose itself
  SuccessThresholds right;
};

/// Throws InputError naming the file and line.
EvalResult scoreEstimates(const ScoreOptions& options);

}  // namespace omnipitch
