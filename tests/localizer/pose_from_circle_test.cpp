// Stages 7 and 8: the center line among the segments through the circle's center picks the
// field's y axis, and the center's position in the robot frame gives the pose pair. Inputs
// are the field model's own lines seen from known poses, so the expected pose is exact.

#include "omnipitch/localizer/pose_from_circle.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "omnipitch/common/error.hpp"
#include "omnipitch/field/field_model.hpp"
#include "seen_lines.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

constexpr double kExactM = 1e-9;  // closed-form geometry: only rounding error
constexpr double kExactRad = 1e-9;

const FieldModel& poseTestField() {
  static const FieldModel model(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  return model;
}

HoughSegments keptSegmentsSeenFrom(const Pose2& field_from_robot) {
  HoughSegments out;
  out.kept = test::straightLinesSeenFrom(poseTestField(), field_from_robot);
  return out;
}

// The pose or its twin, whichever is nearer `truth`: the localizer names either.
double foldedPositionError(const PoseEstimate& e, const Pose2& truth) {
  return std::min((e.field_from_robot.t - truth.t).norm(), (e.twin.t - truth.t).norm());
}
double foldedHeadingError(const PoseEstimate& e, const Pose2& truth) {
  return std::min(std::abs(wrapAngle(e.field_from_robot.theta - truth.theta)),
                  std::abs(wrapAngle(e.twin.theta - truth.theta)));
}

}  // namespace

TEST_CASE("the pose from the center and the y axis is the pose or its twin, at every heading") {
  const double theta =
      GENERATE(0.0, 1e-9, 0.3, M_PI / 2, M_PI / 2 + 1e-9, -M_PI / 2, 2.0, M_PI, -M_PI + 1e-9, -2.5);
  const Pose2 truth(1.2, -0.7, theta);
  INFO("theta " << theta);
  const Eigen::Vector2d center_in_robot = truth.inverse() * Eigen::Vector2d(0, 0);
  // The field's +y axis seen from the robot: its direction rotated by -theta.
  const double y_axis_in_robot = M_PI / 2 - theta;
  const Pose2 pose = poseFromCenterAndAxis(center_in_robot, y_axis_in_robot);
  CHECK(pose.theta > -M_PI / 2);
  CHECK(pose.theta <= M_PI / 2 + kExactRad);
  const Pose2 twin = pose.centerTwin();
  const bool is_truth = (pose.t - truth.t).norm() < kExactM &&
                        std::abs(wrapAngle(pose.theta - truth.theta)) < kExactRad;
  const bool is_twin = (twin.t - truth.t).norm() < kExactM &&
                       std::abs(wrapAngle(twin.theta - truth.theta)) < kExactRad;
  CHECK((is_truth || is_twin));
  // The y axis taken the other way round (phi + pi) is the same line: the same pair.
  const Pose2 flipped = poseFromCenterAndAxis(center_in_robot, y_axis_in_robot + M_PI);
  CHECK((flipped.t - pose.t).norm() < kExactM);
}

TEST_CASE("the center line among the field's lines gives the pose exactly") {
  const Pose2 truth = GENERATE(Pose2(0.8, 0.5, 0.3), Pose2(-1.5, 1.0, -1.2), Pose2(2.0, -2.5, 2.8));
  INFO("truth " << truth.x() << ", " << truth.y() << ", " << truth.theta);
  const HoughSegments segments = keptSegmentsSeenFrom(truth);
  const Eigen::Vector2d center = truth.inverse() * Eigen::Vector2d(0, 0);
  const PoseEstimate e = poseFromCenter(segments, test::principalOf(truth), center, PoseOptions{});
  REQUIRE(e.ok);
  CHECK(foldedPositionError(e, truth) < kExactM);
  CHECK(foldedHeadingError(e, truth) < kExactRad);
  // The center line (the field's y axis, 12 m long, all in view within 6 m) is longer
  // than the segments of the other orientation through the center (none: the x axis has
  // no line but the circle's diameter, which is no line).
  CHECK(e.center_line_support_m > 4.0);
  CHECK(e.other_support_m < e.center_line_support_m);
  CHECK((e.twin.t + e.field_from_robot.t).norm() < kExactM);
}

TEST_CASE("a center line seen only through the robot still decides the axis") {
  // The robot stands on the center line: the noise filter drops the segments through it
  // as posts or robots; the pose stage takes them back.
  const Pose2 truth(0.0, 1.0, 0.4);
  HoughSegments segments = keptSegmentsSeenFrom(truth);
  HoughSegments through_robot;
  for (const HoughSegment& s : segments.kept) {
    const Eigen::Vector2d a = truth * s.floor.a_m, b = truth * s.floor.b_m;
    if (std::abs(a.x()) < 1e-6 && std::abs(b.x()) < 1e-6)  // on the center line x = 0
      through_robot.rejected.emplace_back(s, HoughRejection::kThroughRobot);
    else
      through_robot.kept.push_back(s);
  }
  REQUIRE(!through_robot.rejected.empty());
  const Eigen::Vector2d center = truth.inverse() * Eigen::Vector2d(0, 0);
  const PoseEstimate e =
      poseFromCenter(through_robot, test::principalOf(truth), center, PoseOptions{});
  REQUIRE(e.ok);
  CHECK(foldedPositionError(e, truth) < kExactM);
  // Dropped for another reason (too long, say), they are not taken back.
  for (auto& r : through_robot.rejected) r.second = HoughRejection::kTooLong;
  const PoseEstimate without = poseFromCenter(through_robot, test::principalOf(truth), center, {});
  CHECK_FALSE(without.ok);
  CHECK(without.failure == PoseFailure::kNoCenterLine);
}

TEST_CASE("no principal angle, no circle or no center line: no pose, and the reason") {
  const Pose2 truth(0.8, 0.5, 0.3);
  const HoughSegments segments = keptSegmentsSeenFrom(truth);
  const Eigen::Vector2d center = truth.inverse() * Eigen::Vector2d(0, 0);

  const PoseEstimate no_angle = poseFromCenter(segments, PrincipalAngles{}, center, {});
  CHECK_FALSE(no_angle.ok);
  CHECK(no_angle.failure == PoseFailure::kNoPrincipalAngle);

  CenterCircle circle;  // not found
  const PoseEstimate no_circle = poseFromCircle(segments, test::principalOf(truth), circle, {});
  CHECK_FALSE(no_circle.ok);
  CHECK(no_circle.failure == PoseFailure::kNoCircle);
  CHECK(std::string(poseFailureText(no_circle.failure)) == "no circle");

  // A center 1 m off the true one: no field line runs through it along either axis.
  const Eigen::Vector2d off = center + Eigen::Vector2d(0.7, 0.7);
  const PoseEstimate no_line = poseFromCenter(segments, test::principalOf(truth), off, {});
  CHECK_FALSE(no_line.ok);
  CHECK(no_line.failure == PoseFailure::kNoCenterLine);

  // A found circle: its share of the votes is the confidence.
  circle.ok = true;
  circle.center_m = center;
  circle.votes = 30;
  circle.candidates.assign(40, center);
  const PoseEstimate found = poseFromCircle(segments, test::principalOf(truth), circle, {});
  REQUIRE(found.ok);
  CHECK(found.confidence == Approx(0.75));
}

TEST_CASE("pose options out of range are errors that name the option") {
  PoseOptions o;
  o.angle_tolerance_deg = 45;
  CHECK_THROWS_AS(o.check(), InputError);
  CHECK_THROWS_WITH(o.check(), Catch::Matchers::Contains("angle_tolerance_deg"));
  o = PoseOptions{};
  o.center_line_distance_m = 0;
  CHECK_THROWS_WITH(o.check(), Catch::Matchers::Contains("center_line_distance_m"));
}
