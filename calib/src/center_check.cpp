#include "omnipitch/calib/center_check.hpp"

#include <algorithm>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/text.hpp"

namespace omnipitch {

std::string centerCheckWarning(const CenterCheck& check) {
  if (!check.off) return "";
  return printed(
      "warning: the line edges of %zu frames do not fit the calibration: its center alone "
      "would move (%+.1f, %+.1f) px (%.0f px or more is off); run `omnipitch calib refine` on "
      "these frames\n",
      check.frames, check.offset_px.x(), check.offset_px.y(), kCenterWarnPx);
}

std::optional<RefineFrame> centerCheckFrame(const Localization& localization) {
  // A refused pose counts: a center that is off is what makes the localizer refuse.
  if (localization.hypotheses.empty()) return std::nullopt;
  return RefineFrame{"", keptEdgePixels(localization), localization.estimate.field_from_robot,
                     localization.estimate.ok, poseFailureText(localization.estimate.failure)};
}

std::optional<CenterCheck> checkCenter(const RadialCalibration& calibration,
                                       const NearestLineGrid& field,
                                       const std::vector<RefineFrame>& frames) {
  if (frames.size() < kCenterCheckFrames) return std::nullopt;
  const std::size_t n = std::min(frames.size(), kCenterCheckMaxFrames);  // evenly spread
  std::vector<RefineFrame> fitted;
  for (std::size_t k = 0; k < n; ++k) fitted.push_back(frames[k * frames.size() / n]);
  RefineOptions options;
  options.fit_center = true;
  options.fit_radial = false;
  options.fit_tilt = false;
  options.refused_in_last_round = true;  // it measures, and writes no calibration
  // The check advises; a calibration the refit cannot start from (one whose distance
  // falls somewhere, as a polynomial fitted past what it can follow does) gets none, and
  // the run it was asked for goes on.
  std::optional<RefineResult> refit;
  try {
    refit = refineCalibration(calibration, field, fitted, options);
  } catch (const InputError&) {
    return std::nullopt;
  }
  const RefineResult& r = *refit;
  CenterCheck check;
  check.offset_px = r.center_shift_px;
  check.frames = r.frames.size();
  check.off = check.offset_px.norm() >= kCenterWarnPx;
  return check;
}

}  // namespace omnipitch
