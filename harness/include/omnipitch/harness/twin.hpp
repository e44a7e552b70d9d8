#pragma once
// The twin of a real frame: the frame localized, the field rendered at that pose through
// the frame's own calibration (CalibrationCamera: the floor exactly where the calibration
// puts it; no robots, no body), and the two compared edge by edge, by floor distance.
// What the gap is made of shows band by band: lines the twin draws that the frame has no
// edge for (a calibration off at that distance, blur, lines the field spec lacks), and
// line-like edges of the frame the twin does not explain (markings, tape, carpet edges).

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

struct TwinOptions {
  double viewpoint_height_m = 0;  // the calibration camera's viewpoint above the floor
  double match_px = 2.0;          // an edge this near counts as the same edge
  std::string goal_asset;         // drawn at both goal lines; empty: no goals
  std::vector<double> band_edges_m = {0, 1, 2, 3, 4, 6, 10};
};

/// One band of floor distance [from_m, to_m) from the robot.
struct TwinBand {
  double from_m = 0, to_m = 0;
  int twin_edges = 0;       // pixels on the boundary of the twin's line mask, in the search mask
  int twin_matched = 0;     // ... with an edge of the frame within match_px
  int frame_edges = 0;      // the frame's line-like edge pixels (keptEdgePixels)
  int frame_explained = 0;  // ... within match_px of a twin line edge
};

struct TwinResult {
  Pose2 pose;    // the frame's pose, as localized
  cv::Mat twin;  // the rendered twin (BGR) and its line mask
  cv::Mat twin_line_mask;
  cv::Mat side_by_side;  // the frame with both edge sets drawn | the twin
  std::vector<TwinBand> bands;
  TwinBand all;  // every band together
};

/// `localization`: `frame` through a localizer of `calibration` (it must have a pose);
/// `search_mask`: that localizer's (Localizer::searchMask(); the twin's edges outside it
/// are not counted). Throws InputError when it has no pose, or for a camera the renderer
/// refuses.
TwinResult makeTwin(const cv::Mat& frame, const Localization& localization,
                    const cv::Mat& search_mask, const RadialCalibration& calibration,
                    const FieldSpec& field, const TwinOptions& options);

/// The bands as JSON: from_m, to_m, the four counts and the two shares (null where a band
/// holds no pixel).
nlohmann::json toJson(const TwinResult& twin);

}  // namespace omnipitch
