#pragma once
// Scoring a localizer against ground truth: per frame errors and their aggregates.
//
// The localizer returns a pose and its center-symmetric twin (x, y, theta) ~ (-x, -y,
// theta + pi); on a symmetric field it cannot tell them apart. The folded error is that
// of whichever of the two is nearer the truth in heading (they differ by half a turn;
// near the center spot their positions nearly coincide), the absolute error that of the
// pose it ranked first. A frame without a pose is a failure: it has no error and counts against
// the success rate.

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/field/pose2.hpp"

namespace omnipitch {

struct PoseErrors {
  double position_m;
  double heading_deg;  // |wrapped difference|, in [0, 180]
};

/// The errors of `estimate` against `truth`.
PoseErrors poseErrors(const Pose2& estimate, const Pose2& truth);

struct FrameScore {
  bool ok = false;
  PoseErrors folded{0, 0};    // the nearer of estimate and twin, by heading (valid when ok)
  PoseErrors absolute{0, 0};  // the estimate itself (valid when ok)
  bool twin_nearer = false;   // the folded error is the twin's
};

/// `estimate` is none when the localizer found no pose.
FrameScore scoreFrame(const Pose2& truth, const std::optional<Pose2>& estimate);

struct ErrorStats {
  double median = 0, p95 = 0, max = 0;
  int count = 0;  // values behind them; 0: the others are meaningless
};

ErrorStats errorStats(const std::vector<double>& values);

/// Aggregates of scored frames; `success` counts frames with a pose whose folded error is
/// within the thresholds (a pose metres off is no success).
struct ScoreSummary {
  int frames = 0;
  int with_pose = 0;
  int successes = 0;
  double success_rate = 0;         // successes / frames; 0 without frames
  ErrorStats position_m;           // folded, over the frames with a pose
  ErrorStats heading_deg;          // folded
  ErrorStats absolute_position_m;  // of the estimate as ranked first
  ErrorStats absolute_heading_deg;
};

struct SuccessThresholds {
  double position_m = 0.5;  // a right pose is this near the truth (a wrong circle or the
  double heading_deg = 5;   // wrong principal orientation is metres or tens of degrees off)
};

ScoreSummary summarize(const std::vector<FrameScore>& frames, const SuccessThresholds& right = {});

bool isSuccess(const FrameScore& frame, const SuccessThresholds& right);

}  // namespace omnipitch
