#pragma once
// The frames a calibration is refined on, observed the one way: each localized afresh at
// the calibration of the round (calib refine, its tests, and a team's own code).

#include <opencv2/core.hpp>

#include <cstddef>
#include <functional>
#include <optional>

#include "omnipitch/calib/refine.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"

namespace omnipitch {

/// Hears frame i's localization and what the observer made of it (none: left out).
using LocalizationHeard =
    std::function<void(std::size_t, const Localization&, const std::optional<RefineFrame>&)>;

/// The observer refineCalibration calls for frame `i` at calibration `c`: `frame(i)` is
/// localized by makeLocalizer(c, field, setup), made anew only when `c` differs from the
/// last one. A frame with no pose hypothesis is left out (nullopt); a refused pose is
/// still a start, since a calibration that is off is what makes the localizer refuse
/// (RefineFrame::accepted false: the last round leaves it out).
/// `heard(i, localization, frame)`, when set, hears every localization with what the
/// observer returns for it (progress, logs).
RefineObserver localizingObserver(std::function<cv::Mat(std::size_t)> frame, const FieldSpec& field,
                                  LocalizerSetup setup, LocalizationHeard heard = {});

}  // namespace omnipitch
