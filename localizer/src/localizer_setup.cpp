#include "omnipitch/localizer/localizer_setup.hpp"

#include <algorithm>
#include <utility>

#include "omnipitch/localizer/search_mask.hpp"

namespace omnipitch {

LocalizerOptions calibratedOptions(const RadialCalibration& calibration, LocalizerOptions options) {
  options.fit.calibration_sd = calibration.floorSd();  // the checks expect what it cannot promise
  // Nor finer than a pixel, where the checks ask for it: the floor a pixel spans, from the
  // body (none there) to the reach.
  options.fit.floor_per_px_m.clear();
  if (!(options.fit.inlier_px > 0) && !(options.fit.refine_inlier_px > 0) &&
      !(options.fit.weight_px > 0))
    return options;
  const double farthest = calibration.distance(calibration.maxRadiusPx()).value_or(0.0);
  for (int k = 0; k * kFloorPerPxStepM <= farthest; ++k) {
    const std::optional<double> m = calibration.floorPerPixelM(k * kFloorPerPxStepM);
    options.fit.floor_per_px_m.push_back(std::clamp(m.value_or(0.0), 0.0, 10.0));
  }
  return options;
}

Localizer makeLocalizer(const RadialCalibration& calibration, const FieldSpec& field,
                        const LocalizerSetup& setup) {
  return makeLocalizer(calibration, std::make_shared<const NearestLineGrid>(FieldModel(field)),
                       setup);
}

Localizer makeLocalizer(const RadialCalibration& calibration,
                        std::shared_ptr<const NearestLineGrid> field, const LocalizerSetup& setup) {
  return Localizer(Rectifier::fromCalibration(calibration), std::move(field),
                   calibrationSearchMask(calibration, setup.image_size, setup.rim_px,
                                         setup.body_radius_m, setup.mask_path),
                   calibratedOptions(calibration, setup.options));
}

}  // namespace omnipitch
