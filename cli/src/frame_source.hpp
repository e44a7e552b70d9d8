#pragma once
// Private: what `localize` and `track` share: the options that say how pixels map to the
// floor, and frames read one by one with the localizer built at the first one's size.

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "omnipitch/calib/refine.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"

namespace omnipitch {

struct FrameSourceOptions {
  std::string mirror_path, calib_path, field_path, canny = "cpu", canny_thresholds, mask_path;
  std::optional<double> body_radius_m;  // none: the default of calibrationSearchMask
};

/// --mirror | --calib (exactly one), --field, --canny, --canny-thresholds, --mask,
/// --body-radius.
void addFrameSourceOptions(CLI::App* cmd, FrameSourceOptions& o);

class FrameSource;

/// Warns on `err` when the line edges of `frames` (checkCenter's) say the source's
/// calibration is off; nothing with fewer than kCenterCheckFrames or when it fits.
void warnIfCalibrationOff(const FrameSource& source, const std::vector<RefineFrame>& frames,
                          std::ostream& err);

class FrameSource {
 public:
  /// Loads the field and the mirror or calibration; throws for a bad file.
  explicit FrameSource(const FrameSourceOptions& options);

  /// Reads a frame; the first one builds the localizer at its size, a later one of another
  /// size is an error naming it.
  cv::Mat read(const std::string& path);

  /// Rectify through `calibration` from now on (its search mask too).
  void useCalibration(RadialCalibration calibration);

  /// Valid after the first read().
  const Localizer& localizer() const { return *localizer_; }
  const RadialCalibration& calibration() const { return *calibration_; }
  const FieldModel& fieldModel() const { return field_model_; }
  const FieldSpec& field() const { return field_; }
  /// How the localizer is made: the first frame's size (after the first read()), the
  /// mirror's rim, the mask, the body and the options.
  LocalizerSetup localizerSetup() const;

 private:
  FrameSourceOptions options_;
  FieldSpec field_;
  FieldModel field_model_;
  std::optional<RadialCalibration> calibration_;
  double rim_px_ = 0.0;  // the mirror's rim; 0 without a mirror
  cv::Size size_;
  LocalizerOptions localizer_options_;
  std::unique_ptr<Localizer> localizer_;

  // The localizer of the calibration at size_.
  std::unique_ptr<Localizer> makeLocalizer() const;
};

}  // namespace omnipitch
