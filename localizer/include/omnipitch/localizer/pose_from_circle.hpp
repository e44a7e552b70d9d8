#pragma once
// Stages 7 and 8 (paper Sec. III-F). The center line runs through the circle's center:
// the principal orientation that the segments through the center follow is the field's
// y axis. With the center's position in the robot frame that fixes the pose, up to the
// field's symmetry about its center spot: the pose and its twin (-x, -y, theta + pi).
//
// Robot frame: the field's +y axis points at angle phi = pi/2 - theta, the center spot
// is at c = robot_from_field * 0 = -R(-theta) t, so t = -R(theta) c.

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/center_circle.hpp"
#include "omnipitch/localizer/principal_angles.hpp"

namespace omnipitch {

struct PoseOptions {
  double center_line_distance_m = 0.15;  // a center-line segment's line passes this near the center
  double angle_tolerance_deg = 3.0;      // and follows a principal orientation this closely
  double min_center_line_m = 0.2;        // supporting length needed to decide

  void check() const;
};

/// Why the localizer gave no pose. Each has a stable text (poseFailureText): the CSV and
/// JSON outputs carry it and scripts may compare it.
enum class PoseFailure {
  kNone,              // "": a pose
  kTooFewSegments,    // "too few segments": fewer than four kept after the noise filter
  kNoPrincipalAngle,  // "no principal angle"
  kNoCircle,          // "no circle"
  kNoCenterLine,      // "no center line"
  kNoHypothesis,      // "no circle and no line hypothesis" (with the model fit)
  kPoorModelFit,      // "poor model fit": too few points on the field, or too few inliers
  kLinesBeyondField,  // "lines beyond the field": the points on the field fit, but those
                      // on the run-off around it, where a field has no lines, do not (a
                      // field spec too small, a calibration that maps lines too far)
  kUnseenLines,       // "field lines unseen": the segments fit, but too few of the model's
                      // lines in clear view at the pose show in the frame
  kOffField,          // "pose off the field": the pose lies beyond the field's surroundings
                      // (its outer lines plus border_m), where no robot stands
  kCircleOffField,    // "circle off the field": a circle seen clearly lies where the field
                      // has no arc of its radius at the pose
};
const char* poseFailureText(PoseFailure failure);

struct PoseEstimate {
  bool ok = false;
  PoseFailure failure = PoseFailure::kNone;  // why not, when !ok
  Pose2 field_from_robot;
  Pose2 twin;               // field_from_robot.centerTwin()
  double confidence = 0.0;  // in [0, 1]: the circle's share of the votes, or the model
                            // fit's share of inliers where the localizer checks the pose
  double center_line_support_m = 0.0;
  double other_support_m = 0.0;  // along the other principal orientation, through the center
};

/// The center line is looked for among the kept segments and those the noise filter
/// dropped only for passing near the robot: a robot standing on the center line sees it
/// through itself.
PoseEstimate poseFromCircle(const HoughSegments& segments, const PrincipalAngles& principal,
                            const CenterCircle& circle, const PoseOptions& options);
/// The pose (heading in (-pi/2, pi/2]; the twin is the other) whose center spot is at
/// `center_m` and whose field y axis runs along the direction `y_axis_rad` (robot frame).
Pose2 poseFromCenterAndAxis(const Eigen::Vector2d& center_m, double y_axis_rad);
/// The same for a given center (robot frame), e.g. one of the circle's runners-up.
PoseEstimate poseFromCenter(const HoughSegments& segments, const PrincipalAngles& principal,
                            const Eigen::Vector2d& center_m, const PoseOptions& options);

}  // namespace omnipitch
