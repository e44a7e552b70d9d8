#pragma once
// The field model's straight lines as a robot at a known pose sees them, for the stages
// after the noise filter: exact Hough segments in the robot frame, so that a stage's
// answer can be checked against the pose itself.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <variant>
#include <vector>

#include "omnipitch/field/field_model.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/hough_filter.hpp"
#include "omnipitch/localizer/principal_angles.hpp"

namespace omnipitch::test {

/// The straight lines of `field` with both ends of a 20 cm piece within `range_m` of a
/// robot at `field_from_robot` and none within `hide_m` of the center spot (its area
/// hidden, as robots standing on the circle would), as Hough segments in the robot frame.
inline std::vector<HoughSegment> straightLinesSeenFrom(const FieldModel& field,
                                                       const Pose2& field_from_robot,
                                                       double range_m = 6.0, double hide_m = 0.0) {
  const Pose2 robot_from_field = field_from_robot.inverse();
  std::vector<HoughSegment> out;
  for (const LineElement& e : field.elements()) {
    const auto* s = std::get_if<Segment>(&e.shape);
    if (s == nullptr) continue;
    const int n = std::max(1, static_cast<int>((s->b - s->a).norm() / 0.2));
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d fa = s->a + (s->b - s->a) * i / n;
      const Eigen::Vector2d fb = s->a + (s->b - s->a) * (i + 1) / n;
      if (fa.norm() < hide_m || fb.norm() < hide_m) continue;
      const Eigen::Vector2d a = robot_from_field * fa, b = robot_from_field * fb;
      if (a.norm() > range_m || b.norm() > range_m) continue;
      out.push_back(houghParameters({a, b, 0}));
    }
  }
  return out;
}

/// The principal orientation a robot at `field_from_robot` finds: the field's axes in its
/// frame, folded into [0, pi/2).
inline PrincipalAngles principalOf(const Pose2& field_from_robot) {
  PrincipalAngles p;
  p.ok = true;
  p.angle_rad = std::fmod(std::fmod(-field_from_robot.theta, M_PI / 2) + M_PI / 2, M_PI / 2);
  return p;
}

}  // namespace omnipitch::test
