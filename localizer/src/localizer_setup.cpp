#include "omnipitch/localizer/localizer_setup.hpp"

#include "omnipitch/localizer/search_mask.hpp"

namespace omnipitch {

Localizer makeLocalizer(const RadialCalibration& calibration, const FieldSpec& field,
                        const LocalizerSetup& setup) {
  LocalizerOptions options = setup.options;
  options.fit.calibration_sd = calibration.floorSd();  // the checks expect what it cannot promise
  return Localizer(Rectifier::fromCalibration(calibration), field,
                   calibrationSearchMask(calibration, setup.image_size, setup.rim_px,
                                         setup.body_radius_m, setup.mask_path),
                   options);
}

}  // namespace omnipitch
