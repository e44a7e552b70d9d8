#include "omnipitch/field/field_model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include "test_paths.hpp"

using omnipitch::FieldModel;
using omnipitch::LineKind;

namespace {
constexpr double kTol = 1e-12;  // analytic geometry, only rounding error

FieldModel mslField() {
  return FieldModel(
      omnipitch::loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/msl2023.json")));
}
}  // namespace

TEST_CASE("the line model has every element of an MSL field") {
  const FieldModel field = mslField();
  std::map<LineKind, int> count;
  for (const auto& e : field.elements()) ++count[e.kind];
  CHECK(count[LineKind::kTouchLine] == 2);
  CHECK(count[LineKind::kGoalLine] == 2);
  CHECK(count[LineKind::kCenterLine] == 1);
  CHECK(count[LineKind::kCenterCircle] == 1);
  CHECK(count[LineKind::kPenaltyArea] == 6);
  CHECK(count[LineKind::kGoalArea] == 6);
  CHECK(count[LineKind::kCornerArc] == 4);
  CHECK(count[LineKind::kPenaltyMark] == 2);
  CHECK(count[LineKind::kCenterMark] == 1);
}

TEST_CASE("distances to lines at analytically known points") {
  const FieldModel field = mslField();
  // On the center circle, away from the center line.
  CHECK(field.distanceToNearestLine({2.0 * std::cos(0.7), 2.0 * std::sin(0.7)}) ==
        Approx(0.0).margin(kTol));
  // Halfway between the center spot and the circle on the x axis: 1 m to the circle,
  // 1 m to the center line... and the spot center is 1 m away too.
  CHECK(field.distanceToNearestLine({1.0, 0.0}) == Approx(1.0).margin(kTol));
  // Inside the penalty area near its front line (x = 11 - 2.25 = 8.75).
  CHECK(field.distanceToNearestLine({8.5, 1.0}) == Approx(0.25).margin(kTol));
  // Outside the field, 0.5 m beyond a touch line.
  CHECK(field.distanceToNearestLine({3.0, 7.5}) == Approx(0.5).margin(kTol));
  // Beyond the end of a penalty-area side line, nearest point is its end on the goal line.
  CHECK(field.distanceToNearestLine({11.3, 3.45}) == Approx(0.3).margin(kTol));
}

TEST_CASE("corner arcs bulge into the field with their radius") {
  const FieldModel field = mslField();
  for (const double sx : {1.0, -1.0}) {
    for (const double sy : {1.0, -1.0}) {
      const Eigen::Vector2d corner(sx * 11.0, sy * 7.0);
      // The arc's middle point, 45 degrees into the field.
      const Eigen::Vector2d mid = corner - 0.75 * Eigen::Vector2d(sx, sy).normalized();
      CHECK(field.distanceToNearestLine(mid) == Approx(0.0).margin(kTol));
      // Just outside the touch line next to the corner: the arc does not continue past
      // the lines, so the touch line (0.3 m) is nearest, not the arc's circle.
      const Eigen::Vector2d outside(sx * 10.8, sy * 7.3);
      CHECK(field.distanceToNearestLine(outside) == Approx(0.3).margin(kTol));
    }
  }
}

TEST_CASE("paint distance is zero on the line's width and grows beyond it") {
  const FieldModel field = mslField();
  const double half = field.lineWidth() / 2;
  CHECK(field.distanceToNearestPaint({0.0, 5.0 + 0.5 * half}) == 0.0);  // on the center line
  CHECK(field.distanceToNearestPaint({0.3, 5.0}) == Approx(0.3 - half).margin(kTol));
  // The penalty mark is a disk of the mark diameter.
  CHECK(field.distanceToNearestPaint({7.4 + 0.05, 0.0}) == 0.0);
  CHECK(field.distanceToNearestPaint({7.4 + 0.2, 0.0}) == Approx(0.2 - 0.075).margin(kTol));
  // Lines meet in square corners: the outer corner of the penalty area is painted.
  CHECK(field.distanceToNearestPaint({11.0 - 2.25 - 0.06, 3.45 + 0.06}) == 0.0);
  CHECK(field.distanceToNearestLine({11.0 - 2.25 - 0.06, 3.45 + 0.06}) ==
        Approx(0.06 * std::sqrt(2.0)).margin(kTol));
  CHECK(omnipitch::lineKindName(field.elements()[field.nearestElement({7.45, 0.0})].kind) ==
        std::string("penalty_mark"));
}

TEST_CASE("the line model is symmetric about the center spot") {
  const FieldModel field = mslField();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> x(-12, 12), y(-8, 8);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d p(x(rng), y(rng));
    CHECK(field.distanceToNearestLine(p) == Approx(field.distanceToNearestLine(-p)).margin(1e-12));
  }
}

TEST_CASE("penalty arcs leave the penalty area's front line and markings are lines") {
  omnipitch::FieldSpec spec =
      omnipitch::loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/lab6x4.json"));
  spec.markings.push_back({-1.0, 1.5, 1.0, 1.5});
  const FieldModel field(spec);
  int arcs = 0, markings = 0;
  for (const auto& e : field.elements()) {
    if (e.kind == LineKind::kMarking) {
      ++markings;
      CHECK(field.distanceToNearestLine({0.3, 1.5}) < kTol);
    }
    if (e.kind != LineKind::kPenaltyArc) continue;
    ++arcs;
    const auto& a = std::get<omnipitch::Arc>(e.shape);
    // A semicircle (centered on the area's front line, 0.8 m from the goal line) whose ends
    // lie on that line and whose middle is 0.6 m beyond it, towards the center spot.
    CHECK(a.radius_m == 0.6);
    CHECK(std::abs(a.sweep_rad - M_PI) < 1e-12);
    const double front = a.center.x() > 0 ? 3.0 - 0.8 : -3.0 + 0.8;
    CHECK(std::abs(a.center.x() - front) < kTol);
    for (const double phi : {a.start_rad, a.start_rad + a.sweep_rad}) {
      CHECK(std::abs(a.center.x() + a.radius_m * std::cos(phi) - front) < 1e-12);
    }
    const double mid = a.start_rad + a.sweep_rad / 2;
    CHECK(std::abs(std::abs(a.center.x() + a.radius_m * std::cos(mid)) - (std::abs(front) - 0.6)) <
          1e-12);
    CHECK(lineKindName(e.kind) == std::string("penalty_arc"));
  }
  CHECK(arcs == 2);
  CHECK(markings == 1);
}
