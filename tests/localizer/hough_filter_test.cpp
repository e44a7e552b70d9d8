#include "omnipitch/localizer/hough_filter.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace omnipitch;

namespace {
constexpr double kTol = 1e-12;  // closed-form geometry
FloorSegment seg(double ax, double ay, double bx, double by) { return {{ax, ay}, {bx, by}, 0}; }
}  // namespace

TEST_CASE("Hough parameters of known lines") {
  const HoughSegment vertical = houghParameters(seg(2, -1, 2, 1));
  CHECK(vertical.angle_rad == Approx(M_PI / 2).margin(kTol));
  CHECK(vertical.distance_m == Approx(2.0).margin(kTol));
  CHECK(vertical.length_m == Approx(2.0).margin(kTol));
  // Direction does not matter: the line's angle is taken modulo pi.
  CHECK(houghParameters(seg(2, 1, 2, -1)).angle_rad == Approx(M_PI / 2).margin(kTol));
  // Near the 0 / pi seam both directions land at the same end of [0, pi).
  const double a = houghParameters(seg(-1, 3, 1, 3)).angle_rad;
  const double b = houghParameters(seg(1, 3, -1, 3)).angle_rad;
  CHECK(a >= 0.0);
  CHECK(a < M_PI);
  CHECK(std::min(std::abs(a - b), M_PI - std::abs(a - b)) < 1e-12);
  CHECK(houghParameters(seg(-1, 3, 1, 3)).distance_m == Approx(3.0).margin(kTol));
  // A line through the robot.
  CHECK(houghParameters(seg(1, 1, 2, 2)).distance_m == Approx(0.0).margin(kTol));
}

TEST_CASE("the noise filter drops what the paper drops, and says why") {
  RectifiedSegments in;
  in.segments = {seg(2, -0.5, 2, 0.5),      // a field line piece: kept
                 seg(15, 0, 15, 0.5),       // beyond range
                 seg(2, 0, 2, 0.03),        // too short
                 seg(3, -2, 3, 2),          // too long
                 seg(0.5, 0.5, 2.0, 2.0)};  // radial streak through the robot
  const HoughSegments out = filterSegments(in, HoughFilterOptions{});
  REQUIRE(out.kept.size() == 1);
  CHECK(out.kept[0].distance_m == Approx(2.0));
  REQUIRE(out.rejected.size() == 4);
  CHECK(out.rejected[0].second == HoughRejection::kOutOfRange);
  CHECK(out.rejected[1].second == HoughRejection::kTooShort);
  CHECK(out.rejected[2].second == HoughRejection::kTooLong);
  CHECK(out.rejected[3].second == HoughRejection::kThroughRobot);
  HoughFilterOptions bad;
  bad.max_length_m = 0.01;
  REQUIRE_THROWS_WITH(filterSegments(in, bad), Catch::Matchers::Contains("max_length_m"));
}
