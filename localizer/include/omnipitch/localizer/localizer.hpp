#pragma once
// The reference paper's self-localization, stage by stage (see each stage's header):
//   Canny edges -> edge chains -> line segments -> rectification -> Hough parameters and
//   noise filter -> principal orientations -> center circle -> center line -> pose pair.
// Depends on field and mirror only, so it runs on rendered and on real frames alike.

#include <opencv2/core.hpp>

#include <array>
#include <string>

#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/localizer/center_circle.hpp"
#include "omnipitch/localizer/edge_chains.hpp"
#include "omnipitch/localizer/edge_detector.hpp"
#include "omnipitch/localizer/hough_filter.hpp"
#include "omnipitch/localizer/line_segments.hpp"
#include "omnipitch/localizer/pose_from_circle.hpp"
#include "omnipitch/localizer/principal_angles.hpp"
#include "omnipitch/localizer/rectification.hpp"

namespace omnipitch {

struct LocalizerOptions {
  CannyOptions canny;
  EdgeChainOptions chains;
  LineSegmentOptions segments;
  HoughFilterOptions hough;
  PrincipalAngleOptions principal;
  CenterCircleOptions circle;  // radius_m is taken from the field spec
  PoseOptions pose;
};

/// Milliseconds per stage of one localize() call.
struct StageTimes {
  double canny = 0, chains = 0, segments = 0, rectify = 0, hough = 0, principal = 0, circle = 0,
         pose = 0;
  double afterCanny() const {
    return chains + segments + rectify + hough + principal + circle + pose;
  }
};

struct Localization {
  PoseEstimate estimate;  // ok, reason, pose and twin
  std::string device;     // what ran Canny
  // What each stage produced, for plots and debugging.
  EdgeImage edges;
  EdgeChains chains;
  LineSegments segments;
  RectifiedSegments rectified;
  HoughSegments hough;
  PrincipalAngles principal;
  CenterCircle circle;
  StageTimes ms;
};

class Localizer {
 public:
  /// `search_mask`: CV_8U, non-zero in the mirror's useful annulus (empty: everywhere).
  Localizer(Rectifier rectifier, const FieldSpec& field, cv::Mat search_mask,
            LocalizerOptions options = {});

  Localization localize(const cv::Mat& frame) const;

 private:
  Rectifier rectifier_;
  LocalizerOptions options_;
  EdgeDetector detector_;
};

}  // namespace omnipitch
