#pragma once
// One way to put a localizer together from what a program has: a calibration, the frames'
// size and the mirror's rim, the field, and the options. The command line, the harness,
// calib refine, the benches and the tests all assemble it here, so that a search mask or
// a default changed once is changed for every one of them.

#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <string>

#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// What a localizer needs besides its calibration and its field.
struct LocalizerSetup {
  cv::Size image_size;  // the frames', pixels
  double rim_px = 0.0;  // the mirror rim's radius, pixels; 0: the calibration's reach alone
  // The floor the robot's body hides, metres; none: calibrationSearchMask's default.
  std::optional<double> body_radius_m;
  std::string mask_path;  // a search mask PNG and-ed with the calibration's own; "": none
  LocalizerOptions options;
};

/// `options` with what they take from `calibration`: its floor sd
/// (ModelFitOptions::calibration_sd) and the floor a pixel spans (floor_per_px_m).
LocalizerOptions calibratedOptions(const RadialCalibration& calibration, LocalizerOptions options);

/// The localizer for frames of `setup.image_size` through `calibration` on `field`, its
/// search mask calibrationSearchMask's, its options calibratedOptions'. Throws InputError for a
/// mask that cannot be read or has another size, and for options out of range.
Localizer makeLocalizer(const RadialCalibration& calibration, const FieldSpec& field,
                        const LocalizerSetup& setup);
/// The same on a field's grid made beforehand (the Localizer constructor that shares one).
Localizer makeLocalizer(const RadialCalibration& calibration,
                        std::shared_ptr<const NearestLineGrid> field, const LocalizerSetup& setup);

}  // namespace omnipitch
