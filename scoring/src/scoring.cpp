#include "omnipitch/scoring/scoring.hpp"

#include "omnipitch/common/statistics.hpp"
#include "omnipitch/common/units.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnipitch {

PoseErrors poseErrors(const Pose2& estimate, const Pose2& truth) {
  return {(estimate.t - truth.t).norm(),
          std::abs(wrapAngle(estimate.theta - truth.theta)) * kDegPerRad};
}

FrameScore scoreFrame(const Pose2& truth, const std::optional<Pose2>& estimate) {
  FrameScore s;
  if (!estimate) return s;
  s.ok = true;
  s.absolute = poseErrors(*estimate, truth);
  const PoseErrors twin = poseErrors(estimate->centerTwin(), truth);
  // A pose and its twin differ by half a turn in heading, and by twice the distance from
  // the center spot in position: near the center only the heading tells them apart.
  s.twin_nearer =
      twin.heading_deg < s.absolute.heading_deg ||
      (twin.heading_deg == s.absolute.heading_deg && twin.position_m < s.absolute.position_m);
  s.folded = s.twin_nearer ? twin : s.absolute;
  return s;
}

ErrorStats errorStats(const std::vector<double>& values) {
  ErrorStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  s.median = quantile(values, 0.5);
  s.p95 = quantile(values, 0.95);
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

bool isSuccess(const FrameScore& frame, const SuccessThresholds& right) {
  return frame.ok && frame.folded.position_m <= right.position_m &&
         frame.folded.heading_deg <= right.heading_deg;
}

ScoreSummary summarize(const std::vector<FrameScore>& frames, const SuccessThresholds& right) {
  ScoreSummary s;
  s.frames = static_cast<int>(frames.size());
  std::vector<double> pos, head, abs_pos, abs_head;
  for (const FrameScore& f : frames) {
    if (!f.ok) continue;
    ++s.with_pose;
    s.successes += isSuccess(f, right) ? 1 : 0;
    pos.push_back(f.folded.position_m);
    head.push_back(f.folded.heading_deg);
    abs_pos.push_back(f.absolute.position_m);
    abs_head.push_back(f.absolute.heading_deg);
  }
  s.success_rate = s.frames > 0 ? static_cast<double>(s.successes) / s.frames : 0.0;
  s.position_m = errorStats(pos);
  s.heading_deg = errorStats(head);
  s.absolute_position_m = errorStats(abs_pos);
  s.absolute_heading_deg = errorStats(abs_head);
  return s;
}

}  // namespace omnipitch
