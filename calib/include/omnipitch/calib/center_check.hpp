#pragma once
// Whether the line edges of localized frames say the calibration is off: the center
// refitted alone (the polynomial held), with every frame's pose, to the edges
// (refineCalibration, one round). `localize` and `track` run it on a team's frames and
// warn when the center moves kCenterWarnPx or more, so that `calib refine` is run: a
// center 5-20 px off still gives poses, but poses up to 0.4 m off (the misfit gate of
// tests/e2e/misfit_gates_test.cpp). On rendered frames (tests/e2e/center_check_test.cpp)
// a center 5 px off comes back to 0.02 px; a radial law that is off moves the center too
// (the viewpoint 5 cm higher: 4.7 px), so the alarm says the calibration misfits, not
// which part of it.

#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/calib/refine.hpp"
#include "omnipitch/field/nearest_line_grid.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// Frames with a pose needed before the check says anything: fewer give poses that all
/// lie near one another, whose edges do not fix a center apart from them.
inline constexpr std::size_t kCenterCheckFrames = 10;
/// A center this far off (pixels) is worth refitting.
inline constexpr double kCenterWarnPx = 3.0;
/// More frames than this are thinned evenly: 30 fix a center to a fraction of a pixel,
/// and the fit grows with every frame's thousands of edge pixels.
inline constexpr std::size_t kCenterCheckMaxFrames = 30;

struct CenterCheck {
  Eigen::Vector2d offset_px{0, 0};  // the refitted center minus the calibration's
  std::size_t frames = 0;           // frames fitted
  bool off = false;                 // |offset| >= kCenterWarnPx
};

/// The warning `localize`, `track` and `eval` print for a check that is off ("" when it
/// is not): how far the center alone would move, and to run `calib refine`.
std::string centerCheckWarning(const CenterCheck& check);

/// The frame's edge pixels and pose as the check fits them (as calib refine's observer
/// does: a refused pose too, a center that is off is what makes the localizer refuse);
/// none when the localizer had no pose hypothesis.
std::optional<RefineFrame> centerCheckFrame(const Localization& localization);

/// The check on `frames` (centerCheckFrame's, or a tracked pose with its frame's kept edge
/// pixels); none with fewer than kCenterCheckFrames, or where refineCalibration refuses the
/// calibration (the check advises: it does not stop the run it is part of).
std::optional<CenterCheck> checkCenter(const RadialCalibration& calibration,
                                       const NearestLineGrid& field,
                                       const std::vector<RefineFrame>& frames);

}  // namespace omnipitch
