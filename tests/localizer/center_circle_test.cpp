#include "omnipitch/localizer/center_circle.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "omnipitch/localizer/pose_from_circle.hpp"

using namespace omnipitch;

namespace {
// Chords of an arc, as consecutive pieces of one edge chain, plus their Hough segments.
void addArc(const Eigen::Vector2d& center, double radius, double from, double to, int pieces,
            int chain, LineSegments& image, std::vector<HoughSegment>& kept) {
  for (int i = 0; i < pieces; ++i) {
    const double p0 = from + (to - from) * i / pieces, p1 = from + (to - from) * (i + 1) / pieces;
    const Eigen::Vector2d a = center + radius * Eigen::Vector2d(std::cos(p0), std::sin(p0));
    const Eigen::Vector2d b = center + radius * Eigen::Vector2d(std::cos(p1), std::sin(p1));
    image.segments.push_back({{0, 0}, {0, 0}, chain, 10 * i, 10 * (i + 1)});
    kept.push_back(houghParameters({a, b, static_cast<int>(image.segments.size()) - 1}));
  }
}

// The estimate or its twin equals the truth (exact inputs: only rounding error).
void checkPoseOrTwin(const PoseEstimate& p, const Pose2& truth) {
  constexpr double kExact = 1e-6;
  const Pose2& near = (p.field_from_robot.t - truth.t).norm() < (p.twin.t - truth.t).norm()
                          ? p.field_from_robot
                          : p.twin;
  CHECK((near.t - truth.t).norm() < kExact);
  CHECK(std::abs(wrapAngle(near.theta - truth.theta)) < kExact);
}

void addLine(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int chain, LineSegments& image,
             std::vector<HoughSegment>& kept) {
  image.segments.push_back({{0, 0}, {0, 0}, chain, 0, 10});
  kept.push_back(houghParameters({a, b, static_cast<int>(image.segments.size()) - 1}));
}
}  // namespace

TEST_CASE("the center circle is found from neighbouring arc pieces") {
  constexpr double kExactArcM = 1e-6;  // exact chords: only the fit's own error
  const Eigen::Vector2d center(3.0, -1.0);
  LineSegments image;
  std::vector<HoughSegment> kept;
  addArc(center, 2.0, 2.0, 4.5, 30, 0, image, kept);  // 2.5 rad of the circle
  // Straight lines on other chains vote for nothing.
  addLine({-2, -3}, {-2, 3}, 1, image, kept);
  addLine({-2, 3}, {1, 3}, 1, image, kept);
  CenterCircleOptions o;
  const CenterCircle c = findCenterCircle(kept, image, o);
  REQUIRE(c.ok);
  CHECK(c.votes >= 20);
  CHECK((c.center_m - center).norm() < kExactArcM);
}

TEST_CASE("a noisy arc still gives its center to a few centimetres") {
  constexpr double kNoisyM = 0.03;
  const Eigen::Vector2d center(-2.0, 4.0);
  LineSegments image;
  std::vector<HoughSegment> kept;
  addArc(center, 2.0, -1.0, 1.5, 25, 0, image, kept);
  std::mt19937 rng(12345);
  std::normal_distribution<double> noise(0.0, 0.01);  // 1 cm end-point noise
  for (HoughSegment& h : kept) {
    h.floor.a_m += Eigen::Vector2d(noise(rng), noise(rng));
    h.floor.b_m += Eigen::Vector2d(noise(rng), noise(rng));
    h = houghParameters(h.floor);
  }
  const CenterCircle c = findCenterCircle(kept, image, {});
  REQUIRE(c.ok);
  CHECK((c.center_m - center).norm() < kNoisyM);
}

TEST_CASE("no circle in straight lines") {
  LineSegments image;
  std::vector<HoughSegment> kept;
  for (int i = 0; i < 10; ++i) addLine({1.0 + 0.2 * i, 2.0}, {1.2 + 0.2 * i, 2.0}, 0, image, kept);
  const CenterCircle c = findCenterCircle(kept, image, {});
  CHECK_FALSE(c.ok);
}

TEST_CASE("the pose follows from the circle center and the center line, up to the twin") {
  constexpr double kExact = 1e-9;
  const double heading = GENERATE(0.3, -2.0, 1.57, 3.1);
  const Pose2 truth(-1.5, 2.5, heading);
  const Pose2 robot_from_field = truth.inverse();
  LineSegments image;
  std::vector<HoughSegment> kept;
  // The center line pieces through the center spot (field x = 0), and a touch line.
  for (int i = -5; i < 5; ++i) {
    addLine(robot_from_field * Eigen::Vector2d(0, 0.3 * i),
            robot_from_field * Eigen::Vector2d(0, 0.3 * i + 0.25), 0, image, kept);
  }
  for (int i = 0; i < 8; ++i) {
    addLine(robot_from_field * Eigen::Vector2d(-4 + 0.5 * i, 7),
            robot_from_field * Eigen::Vector2d(-3.6 + 0.5 * i, 7), 1, image, kept);
  }
  PrincipalAngles principal = findPrincipalAngles(kept, {});
  REQUIRE(principal.ok);
  CenterCircle circle;
  circle.ok = true;
  circle.center_m = robot_from_field * Eigen::Vector2d(0, 0);
  HoughSegments hough;
  hough.kept = kept;
  const PoseEstimate p = poseFromCircle(hough, principal, circle, {});
  REQUIRE(p.ok);
  checkPoseOrTwin(p, truth);
  CHECK(p.center_line_support_m > 2.0);
  CHECK(p.other_support_m < kExact + 0.3);  // only the touch line's stray pieces, if any

  // Without the center line there is no decision.
  HoughSegments touch_only;
  touch_only.kept.assign(kept.begin() + 10, kept.end());
  const PoseEstimate q =
      poseFromCircle(touch_only, findPrincipalAngles(touch_only.kept, {}), circle, {});
  CHECK_FALSE(q.ok);
  CHECK(q.failure == PoseFailure::kNoCenterLine);
  CHECK(std::string(poseFailureText(q.failure)) == "no center line");
}

TEST_CASE("a robot standing on the center line still finds it") {
  const Pose2 truth(0.05, 3.0, 0.7);  // on the center line, 3 m from the center spot
  const Pose2 robot_from_field = truth.inverse();
  RectifiedSegments rectified;
  for (int i = -8; i < 8; ++i) {  // center line pieces, through the robot
    rectified.segments.push_back({robot_from_field * Eigen::Vector2d(0, 0.3 * i),
                                  robot_from_field * Eigen::Vector2d(0, 0.3 * i + 0.25), 0});
  }
  for (int i = 0; i < 8; ++i) {  // a touch line
    rectified.segments.push_back({robot_from_field * Eigen::Vector2d(-4 + 0.5 * i, 7),
                                  robot_from_field * Eigen::Vector2d(-3.6 + 0.5 * i, 7), 0});
  }
  const HoughSegments hough = filterSegments(rectified, {});
  REQUIRE_FALSE(hough.rejected.empty());  // the pieces through the robot
  CenterCircle circle;
  circle.ok = true;
  circle.center_m = robot_from_field * Eigen::Vector2d(0, 0);
  PrincipalAngles principal = findPrincipalAngles(hough.kept, {});
  REQUIRE(principal.ok);
  const PoseEstimate p = poseFromCircle(hough, principal, circle, {});
  REQUIRE(p.ok);
  checkPoseOrTwin(p, truth);
}
