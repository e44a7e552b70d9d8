#pragma once
// Private: the pictures `omnipitch localize --debug-dir` writes for every image.

#include <opencv2/core.hpp>

#include <string>

#include "omnipitch/field/field_model.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// `<stem>_omni.png`: the frame with the kept segments (green), the rejected ones (red),
/// the center-circle candidates (yellow) and the chosen center (magenta cross).
/// `<stem>_top.png`: the field from above (scaled to 1200 x 800 at most) with the field
/// model (grey) and the rectified segments laid at the estimated pose (green kept, red
/// rejected), the robot as a blue arrow; in the robot frame when no pose came out.
void writeLocalizationDebug(const std::string& dir, const std::string& stem, const cv::Mat& frame,
                            const Localization& result, const RadialCalibration& calibration,
                            const FieldModel& field);

}  // namespace omnipitch
