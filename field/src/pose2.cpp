#include "omnipitch/field/pose2.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace omnipitch {

double wrapAngle(double angle_rad) {
  // std::remainder gives [-pi, pi]; move the lower end over so the range is (-pi, pi].
  const double w = std::remainder(angle_rad, 2.0 * M_PI);
  return w <= -M_PI ? w + 2.0 * M_PI : w;
}

Eigen::Matrix2d Pose2::rotation() const { return Eigen::Rotation2Dd(theta).toRotationMatrix(); }

Pose2 Pose2::operator*(const Pose2& b_from_c) const {
  Pose2 out;
  out.t = rotation() * b_from_c.t + t;
  out.theta = wrapAngle(theta + b_from_c.theta);
  return out;
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p_in_b) const {
  return rotation() * p_in_b + t;
}

Pose2 Pose2::inverse() const {
  Pose2 out;
  out.theta = wrapAngle(-theta);
  out.t = -(out.rotation() * t);
  return out;
}

Pose2 interpolate(const Pose2& a, const Pose2& b, double w) {
  Pose2 p;
  p.t = a.t + w * (b.t - a.t);
  p.theta = wrapAngle(a.theta + w * wrapAngle(b.theta - a.theta));
  return p;
}

Pose2 Pose2::centerTwin() const { return Pose2(-t.x(), -t.y(), wrapAngle(theta + M_PI)); }

}  // namespace omnipitch
