#include "omnipitch/field/pose2.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using omnipitch::PointMap;
using omnipitch::Pose2;
using omnipitch::wrapAngle;

namespace {
constexpr double kSe2Tol = 1e-12;  // closed-form SE(2) arithmetic, only rounding error
}

TEST_CASE("wrapAngle maps the degenerate angles into the half-open range from -pi to pi") {
  const double a =
      GENERATE(0.0, 1e-9, -1e-9, M_PI, -M_PI, 3 * M_PI, -3 * M_PI, 2 * M_PI, 7.5, -7.5, 100.0);
  const double w = wrapAngle(a);
  CHECK(w > -M_PI);
  CHECK(w <= M_PI);
  // Same direction as the input.
  CHECK(std::abs(std::sin(w) - std::sin(a)) < 1e-12);
  CHECK(std::abs(std::cos(w) - std::cos(a)) < 1e-12);
}

TEST_CASE("wrapAngle keeps +pi and turns -pi into +pi") {
  CHECK(wrapAngle(M_PI) == Approx(M_PI).margin(kSe2Tol));
  CHECK(wrapAngle(-M_PI) == Approx(M_PI).margin(kSe2Tol));
  CHECK(wrapAngle(1e-9) == Approx(1e-9).margin(1e-18));
}

TEST_CASE("pose composition, inverse and point mapping agree") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> pos(-10, 10), ang(-4, 4);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a_from_b(pos(rng), pos(rng), ang(rng));
    const Pose2 b_from_c(pos(rng), pos(rng), ang(rng));
    const Eigen::Vector2d p_in_c(pos(rng), pos(rng));
    // (a_from_b * b_from_c) p == a_from_b (b_from_c p)
    CHECK(((a_from_b * b_from_c) * p_in_c - a_from_b * (b_from_c * p_in_c)).norm() < 1e-10);
    // inverse round trip
    const Pose2 identity = a_from_b * a_from_b.inverse();
    CHECK(identity.t.norm() < 1e-10);
    CHECK(std::abs(identity.theta) < 1e-12);
    CHECK((a_from_b.inverse() * (a_from_b * p_in_c) - p_in_c).norm() < 1e-10);
    // The map with its rotation worked out once gives the very same point.
    CHECK(PointMap(a_from_b)(p_in_c) == a_from_b * p_in_c);
  }
}

TEST_CASE("a robot at (1, 0) facing +y sees the field origin on its left, 1 m away") {
  const Pose2 field_from_robot(1.0, 0.0, M_PI / 2);
  const Eigen::Vector2d origin_in_robot = field_from_robot.inverse() * Eigen::Vector2d(0, 0);
  CHECK(origin_in_robot.x() == Approx(0.0).margin(kSe2Tol));
  CHECK(origin_in_robot.y() == Approx(1.0).margin(kSe2Tol));
}

TEST_CASE("the center twin is the point reflection through the center spot") {
  const Pose2 p(3.0, -1.5, 0.25);
  const Pose2 twin = p.centerTwin();
  CHECK(twin.x() == Approx(-3.0));
  CHECK(twin.y() == Approx(1.5));
  CHECK(twin.theta == Approx(0.25 - M_PI));
  // A point seen by the robot lands at the reflected field point from the twin.
  const Eigen::Vector2d seen(2.0, 0.7);
  CHECK((twin * seen + p * seen).norm() < 1e-12);
  // Twice is the identity.
  const Pose2 back = twin.centerTwin();
  CHECK((back.t - p.t).norm() < kSe2Tol);
  CHECK(wrapAngle(back.theta - p.theta) == Approx(0.0).margin(kSe2Tol));
}
