#include "omnipitch/localizer/pose_from_circle.hpp"

#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {

void PoseOptions::check() const {
  std::ostringstream s;
  if (!(center_line_distance_m > 0))
    s << "'center_line_distance_m' = " << center_line_distance_m << ": expected > 0";
  else if (!(angle_tolerance_deg > 0 && angle_tolerance_deg < 45))
    s << "'angle_tolerance_deg' = " << angle_tolerance_deg << ": expected (0, 45)";
  else if (!(min_center_line_m >= 0))
    s << "'min_center_line_m' = " << min_center_line_m << ": expected >= 0";
  if (!s.str().empty()) throw InputError("pose option " + s.str());
}

const char* poseFailureText(PoseFailure failure) {
  switch (failure) {
    case PoseFailure::kNone:
      return "";
    case PoseFailure::kTooFewSegments:
      return "too few segments";
    case PoseFailure::kNoPrincipalAngle:
      return "no principal angle";
    case PoseFailure::kNoCircle:
      return "no circle";
    case PoseFailure::kNoCenterLine:
      return "no center line";
    case PoseFailure::kNoHypothesis:
      return "no circle and no line hypothesis";
    case PoseFailure::kPoorModelFit:
      return "poor model fit";
    case PoseFailure::kLinesBeyondField:
      return "lines beyond the field";
    case PoseFailure::kUnseenLines:
      return "field lines unseen";
    case PoseFailure::kOffField:
      return "pose off the field";
    case PoseFailure::kCircleOffField:
      return "circle off the field";
  }
  return "unknown";
}

PoseEstimate poseFromCircle(const HoughSegments& segments, const PrincipalAngles& principal,
                            const CenterCircle& circle, const PoseOptions& options) {
  if (principal.ok && !circle.ok) {
    PoseEstimate out;
    out.failure = PoseFailure::kNoCircle;
    return out;
  }
  PoseEstimate out = poseFromCenter(segments, principal, circle.center_m, options);
  if (out.ok && !circle.candidates.empty())
    out.confidence = static_cast<double>(circle.votes) / circle.candidates.size();
  return out;
}

PoseEstimate poseFromCenter(const HoughSegments& segments, const PrincipalAngles& principal,
                            const Eigen::Vector2d& center_m, const PoseOptions& options) {
  options.check();
  PoseEstimate out;
  if (!principal.ok) {
    out.failure = PoseFailure::kNoPrincipalAngle;
    return out;
  }
  const double tol = options.angle_tolerance_deg * kRadPerDeg;
  // Angle difference of two line directions, modulo pi.
  const auto lineAngleDiff = [](double a, double b) {
    double d = std::fmod(std::abs(a - b), M_PI);
    return std::min(d, M_PI - d);
  };
  const double family[2] = {principal.angle_rad, principal.angle_rad + M_PI / 2};
  double support[2] = {0.0, 0.0};
  std::vector<const HoughSegment*> candidates;
  for (const HoughSegment& s : segments.kept) candidates.push_back(&s);
  for (const auto& [s, why] : segments.rejected) {
    if (why == HoughRejection::kThroughRobot) candidates.push_back(&s);
  }
  for (const HoughSegment* c : candidates) {
    const HoughSegment& s = *c;
    const Eigen::Vector2d d = s.floor.b_m - s.floor.a_m;
    const Eigen::Vector2d ac = center_m - s.floor.a_m;
    const double line_distance = std::abs(d.x() * ac.y() - d.y() * ac.x()) / s.length_m;
    if (line_distance > options.center_line_distance_m) continue;
    for (int f = 0; f < 2; ++f) {
      if (lineAngleDiff(s.angle_rad, family[f]) <= tol) support[f] += s.length_m;
    }
  }
  const int winner = support[1] > support[0] ? 1 : 0;
  out.center_line_support_m = support[winner];
  out.other_support_m = support[1 - winner];
  if (out.center_line_support_m < options.min_center_line_m) {
    out.failure = PoseFailure::kNoCenterLine;
    return out;
  }
  out.ok = true;
  out.field_from_robot = poseFromCenterAndAxis(center_m, family[winner]);
  out.twin = out.field_from_robot.centerTwin();
  return out;
}

Pose2 poseFromCenterAndAxis(const Eigen::Vector2d& center_m, double y_axis_rad) {
  // The field's y axis at phi in the robot frame: theta = pi/2 - phi, modulo pi.
  double theta = wrapAngle(M_PI / 2 - y_axis_rad);
  if (theta > M_PI / 2) theta -= M_PI;
  if (theta <= -M_PI / 2) theta += M_PI;
  Pose2 pose(0.0, 0.0, theta);
  pose.t = -(pose.rotation() * center_m);
  return pose;
}

}  // namespace omnipitch
