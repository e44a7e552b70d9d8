#pragma once
// Rigid motions of the plane, SE(2).
//
// A pose `a_from_b` maps points of frame b into frame a:  p_in_a = R(theta) p_in_b + t.
// Composition follows the names: a_from_b * b_from_c = a_from_c.
// The localizer's output is `field_from_robot`.

#include <Eigen/Core>

#include <cmath>

#include "omnipitch/common/units.hpp"

namespace omnipitch {

/// Wraps an angle (radians) into (-pi, pi].
double wrapAngle(double angle_rad);

/// Rigid 2D transform: translation `t` (metres) and rotation `theta` (radians).
struct Pose2 {
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  double theta = 0.0;  // radians, kept as given; use wrapAngle() to normalize

  Pose2() = default;
  Pose2(double x, double y, double theta_rad) : t(x, y), theta(theta_rad) {}

  double x() const { return t.x(); }
  double y() const { return t.y(); }
  Eigen::Matrix2d rotation() const;

  /// a_from_b * b_from_c = a_from_c.
  Pose2 operator*(const Pose2& b_from_c) const;
  /// p_in_a = a_from_b * p_in_b. Each call works out the rotation (a cosine and a sine);
  /// a loop over many points takes a PointMap instead.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_in_b) const;
  /// b_from_a.
  Pose2 inverse() const;

  /// The pose that looks the same on a field that is symmetric about its center spot:
  /// the point reflection (x, y, theta) -> (-x, -y, theta + pi), heading wrapped.
  Pose2 centerTwin() const;
};

/// The pose a share `w` of the way from `a` to `b`: the translation linearly, the heading
/// the shorter way round (wrapped); `w` outside [0, 1] extrapolates.
Pose2 interpolate(const Pose2& a, const Pose2& b, double w);

/// A pose's map of points with its rotation worked out once: the same points as
/// Pose2::operator*, for loops over many of them.
class PointMap {
 public:
  explicit PointMap(const Pose2& a_from_b) : rotation_(a_from_b.rotation()), t_(a_from_b.t) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& p_in_b) const {
    return rotation_ * p_in_b + t_;
  }

 private:
  Eigen::Matrix2d rotation_;
  Eigen::Vector2d t_;
};

}  // namespace omnipitch
