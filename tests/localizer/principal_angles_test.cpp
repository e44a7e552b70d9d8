#include "omnipitch/localizer/principal_angles.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "omnipitch/field/field_model.hpp"
#include "omnipitch/field/pose2.hpp"
#include "seen_lines.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {
// The straight field lines within 6 m of a robot at `pose`, cut into 20 cm pieces, as
// Hough segments in the robot frame.
std::vector<HoughSegment> fieldSegmentsSeenFrom(const Pose2& field_from_robot) {
  static const FieldModel field(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  return test::straightLinesSeenFrom(field, field_from_robot);
}

double quarterTurnError(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI / 2);
  return std::min(d, M_PI / 2 - d);
}
}  // namespace

TEST_CASE("the principal angle is the field's orientation modulo 90 degrees") {
  constexpr double kTolRad = 0.05 * M_PI / 180;  // exact segments: only the estimator's own error
  const double heading_deg = GENERATE(0.0, 0.4, 17.0, 44.9, 45.0, 89.6, 123.0, -60.0, 179.9);
  const Pose2 pose(-3.0, 2.0, heading_deg * M_PI / 180);
  const PrincipalAngles p = findPrincipalAngles(fieldSegmentsSeenFrom(pose), {});
  REQUIRE(p.ok);
  // The field's x axis points at -theta in the robot frame.
  CHECK(quarterTurnError(p.angle_rad, -pose.theta) < kTolRad);
  CHECK(p.angle_rad >= 0.0);
  CHECK(p.angle_rad < M_PI / 2);
}

TEST_CASE("random clutter segments do not move the principal angle") {
  constexpr double kTolRad = 0.3 * M_PI / 180;
  const Pose2 pose(2.0, -1.0, 0.3);
  std::vector<HoughSegment> segs = fieldSegmentsSeenFrom(pose);
  const std::size_t field_count = segs.size();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> pos(-5, 5), ang(0, M_PI), len(0.1, 0.4);
  for (std::size_t i = 0; i < field_count; ++i) {  // as many noise pieces as line pieces
    const Eigen::Vector2d a(pos(rng), pos(rng));
    const double t = ang(rng), l = len(rng);
    segs.push_back(houghParameters({a, a + l * Eigen::Vector2d(std::cos(t), std::sin(t)), 0}));
  }
  const PrincipalAngles p = findPrincipalAngles(segs, {});
  REQUIRE(p.ok);
  CHECK(quarterTurnError(p.angle_rad, -pose.theta) < kTolRad);
}

TEST_CASE("too little support gives no principal angle") {
  const std::vector<HoughSegment> few{houghParameters({{1, 1}, {1.2, 1}, 0}),
                                      houghParameters({{2, 1}, {2.2, 1}, 0})};
  CHECK_FALSE(findPrincipalAngles(few, {}).ok);
  CHECK_FALSE(findPrincipalAngles({}, {}).ok);
}
