#include "omnipitch/localizer/model_fit.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <variant>

#include "omnipitch/localizer/line_hypotheses.hpp"
#include "omnipitch/localizer/principal_angles.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

FieldModel mslField() {
  return FieldModel(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
}

// What a robot at `truth` sees of the field's lines within `range_m`: pieces of about half
// a metre of every line and arc, in the robot frame.
std::vector<HoughSegment> seenLines(const FieldModel& field, const Pose2& truth, double range_m) {
  const Pose2 robot_from_field = truth.inverse();
  std::vector<HoughSegment> out;
  const auto add = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if ((a - truth.t).norm() > range_m || (b - truth.t).norm() > range_m) return;
    out.push_back(houghParameters({robot_from_field * a, robot_from_field * b, 0}));
  };
  for (const LineElement& e : field.elements()) {
    if (const auto* s = std::get_if<Segment>(&e.shape)) {
      const int n = static_cast<int>(std::ceil((s->b - s->a).norm() / 0.5));
      for (int i = 0; i < n; ++i)
        add(s->a + (s->b - s->a) * i / n, s->a + (s->b - s->a) * (i + 1.0) / n);
    } else if (const auto* arc = std::get_if<Arc>(&e.shape)) {
      const int n = static_cast<int>(std::ceil(arc->sweep_rad * arc->radius_m / 0.5));
      for (int i = 0; i < n; ++i) {
        const double p0 = arc->start_rad + arc->sweep_rad * i / n;
        const double p1 = arc->start_rad + arc->sweep_rad * (i + 1.0) / n;
        add(arc->center + arc->radius_m * Eigen::Vector2d(std::cos(p0), std::sin(p0)),
            arc->center + arc->radius_m * Eigen::Vector2d(std::cos(p1), std::sin(p1)));
      }
    }
  }
  return out;
}

// The floor a pixel spans coarsens from 1 cm at the robot to 40 cm at 8 m (an equiangular
// mirror's 32.5 cm at 8 m, sweeps.md), every kFloorPerPxStepM.
std::vector<double> coarseningFloor() {
  std::vector<double> table;
  for (int k = 0; k * kFloorPerPxStepM <= 8.0; ++k)
    table.push_back(0.01 + 0.39 * std::pow(k * kFloorPerPxStepM / 8.0, 2));
  return table;
}

}  // namespace

TEST_CASE("the model fit pulls a perturbed pose back onto the field's lines") {
  const FieldModel field = mslField();
  const NearestLineGrid grid(field);
  const Pose2 truth(-6.3, 2.1, 0.7);
  const std::vector<Eigen::Vector2d> points = samplePoints(seenLines(field, truth, 7.0), 0.25);
  REQUIRE(points.size() > 100);
  const ModelFitOptions o;
  const Pose2 start(truth.x() + 0.08, truth.y() - 0.06, truth.theta + 1.5 * M_PI / 180);
  const ModelFit fit = fitFieldModel(points, grid, start, o);
  // Chords of the arcs are off the arcs by up to 1.6 cm (corner arc, 0.5 m pieces); the
  // straight lines are exact, so the pose comes back to well under that.
  CHECK((fit.field_from_robot.t - truth.t).norm() < 0.005);
  CHECK(std::abs(wrapAngle(fit.field_from_robot.theta - truth.theta)) < 0.1 * M_PI / 180);
  CHECK(fit.inlier_fraction == 1.0);
  CHECK(fit.median_distance_m < 0.005);

  // Scored only, the perturbed pose stays where it is and fits worse.
  ModelFitOptions score_only = o;
  score_only.refine = false;
  const ModelFit scored = fitFieldModel(points, grid, start, score_only);
  CHECK((scored.field_from_robot.t - start.t).norm() < 1e-12);
  CHECK(scored.median_distance_m > 0.03);
  CHECK(countInliers(points, grid, {truth}, o) == std::vector<int>{fit.points});
}

TEST_CASE("a start beyond the tolerance is drawn in by the wider first refinement") {
  // A line hypothesis may start up to 0.45 m off (its vote's 0.2 m cells and 0.25 m
  // strips); the tolerance at 1-5 m is 0.12-0.20 m, so few points are inliers there to
  // pull the pose.
  const FieldModel field = mslField();
  const NearestLineGrid grid(field);
  const Pose2 truth(7.5, -3.0, 0.4);  // near a goal line and a penalty area's corner
  const std::vector<Eigen::Vector2d> points = samplePoints(seenLines(field, truth, 5.0), 0.25);
  REQUIRE(points.size() > 50);
  const ModelFitOptions o;
  const Pose2 start(truth.x() + 0.35, truth.y(), truth.theta + 2.0 * M_PI / 180);
  const ModelFit plain = fitFieldModel(points, grid, start, o);
  const ModelFit captured = fitFieldModel(points, grid, start, o, 0.25);
  const double plain_off = (plain.field_from_robot.t - truth.t).norm();
  const double captured_off = (captured.field_from_robot.t - truth.t).norm();
  std::printf(
      "start 0.35 m off: plain refinement %.3f m off (inliers %.2f), captured %.4f m (%.2f)\n",
      plain_off, plain.inlier_fraction, captured_off, captured.inlier_fraction);
  CHECK(plain_off > 0.1);  // the case the capture is for
  CHECK(captured_off < 0.01);
  CHECK(std::abs(wrapAngle(captured.field_from_robot.theta - truth.theta)) < 0.2 * M_PI / 180);
  CHECK(captured.inlier_fraction > 0.95);
}

TEST_CASE("the evidence checks' tolerance is at least inlier_px of the floor a pixel spans") {
  ModelFitOptions o;
  o.inlier_px = 2;
  CHECK(o.evidenceToleranceM(8.0) == Approx(0.10 + 0.02 * 8));  // no table: the linear law
  // A far floor coarsening (coarseningFloor): the pixels rule beyond where 2 px pass the law.
  o.floor_per_px_m = coarseningFloor();
  CHECK(o.floorPerPxAt(8.0) == Approx(0.40));
  CHECK(o.floorPerPxAt(12.0) == Approx(0.40));  // beyond the table: its last entry
  CHECK(o.floorPerPxAt(1e300) == Approx(0.40));
  CHECK(o.floorPerPxAt(-1.0) == Approx(0.01));  // before it: the first
  CHECK(o.evidenceToleranceM(8.0) == Approx(2 * 0.40));
  CHECK(o.evidenceToleranceM(2.0) == Approx(0.10 + 0.02 * 2));  // 2 x 3.4 cm: the law's
  CHECK(o.inlierToleranceM(8.0) == Approx(0.10 + 0.02 * 8));    // the refinement's: the law
  o.calibration_sd = {{1.0, 0.05}};
  CHECK(o.evidenceToleranceM(8.0) == Approx(2 * 0.40 + 2 * 0.05));
  // refine_inlier_px does the same for the refinement.
  o.calibration_sd.clear();
  o.refine_inlier_px = 3;
  CHECK(o.inlierToleranceM(8.0) == Approx(3 * 0.40));
  CHECK(o.inlierToleranceM(1.0) == Approx(0.10 + 0.02 * 1));
  CHECK(o.evidenceToleranceM(8.0) == Approx(2 * 0.40));
  o.refine_inlier_px = -1;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("refine_inlier_px"));
}

TEST_CASE("weight_px weighs a point by the floor its pixels span, so far points pull less") {
  // Every point beyond 4 m off by 8 cm, one way (in the robot frame): where a pixel spans
  // decimetres, an edge found a fraction of a pixel off is that far off. Near the center
  // circle, whose arcs and the halfway line pin both directions down within 4 m.
  const FieldModel field = mslField();
  const NearestLineGrid grid(field);
  const Pose2 truth(0.6, -0.4, 0.7);
  std::vector<Eigen::Vector2d> points = samplePoints(seenLines(field, truth, 8.0), 0.25);
  for (Eigen::Vector2d& p : points)
    if (p.norm() > 4.0) p += Eigen::Vector2d(0.08, 0.0);
  ModelFitOptions o;
  o.floor_per_px_m = coarseningFloor();
  const ModelFit plain = fitFieldModel(points, grid, truth, o);
  o.weight_px = 5;
  const ModelFit weighted = fitFieldModel(points, grid, truth, o);
  const double plain_off = (plain.field_from_robot.t - truth.t).norm();
  const double weighted_off = (weighted.field_from_robot.t - truth.t).norm();
  std::printf("far points 8 cm off: the pose %.2f cm off, weighted by pixels %.2f cm\n",
              100 * plain_off, 100 * weighted_off);
  CHECK(weighted_off < 0.5 * plain_off);
  CHECK(weighted.inliers == plain.inliers);  // the tolerance, and so the inliers, unchanged
  // Near the robot the tolerance rules (5 px of 1.6 cm is 8 cm < 12 cm at 1 m): with only
  // near points, the weights are the tolerance's and the fit the same.
  const std::vector<Eigen::Vector2d> near = samplePoints(seenLines(field, truth, 1.5), 0.25);
  ModelFitOptions near_o;
  near_o.floor_per_px_m = coarseningFloor();
  const Pose2 start(truth.x() + 0.05, truth.y(), truth.theta);
  const Pose2 a = fitFieldModel(near, grid, start, near_o).field_from_robot;
  near_o.weight_px = 5;
  const Pose2 b = fitFieldModel(near, grid, start, near_o).field_from_robot;
  CHECK((a.t - b.t).norm() < 1e-9);
  near_o.weight_px = 101;
  CHECK_THROWS_WITH(near_o.check(), Catch::Contains("weight_px"));
}

TEST_CASE("edge_share fits a point to its paint's edge, so a line whose one edge is seen holds") {
  // Canny finds a line's two paint edges, half its width from its centerline on either
  // side. Within 4 m both are seen here; beyond, only the edge that faces the robot (a far
  // line's other edge lost, or hidden), which pulls a fit to the centerlines toward it.
  const FieldModel field = mslField();
  const NearestLineGrid grid(field);
  const Pose2 truth(-6.3, 2.1, 0.7);
  const double half = field.spec().line_width_m / 2;
  const Pose2 robot_from_field = truth.inverse();
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector2d& p : samplePoints(seenLines(field, truth, 7.0), 0.25)) {
    const Eigen::Vector2d q = truth * p;
    // The line's normal at q, toward the robot's side.
    const Eigen::Vector2d toward = q + 0.02 * (truth.t - q).normalized();
    const Eigen::Vector2d n = (toward - grid.nearestCenterlinePoint(toward)).normalized();
    points.push_back(robot_from_field * (q + half * n));
    if (p.norm() <= 4.0) points.push_back(robot_from_field * (q - half * n));
  }
  ModelFitOptions o;  // edge_share 0 by default: to the centerlines
  const double centerline_off =
      (fitFieldModel(points, grid, truth, o).field_from_robot.t - truth.t).norm();
  // Half the half-width (the share the sweeps favour): about half the pull.
  o.edge_share = 0.5;
  const double half_off =
      (fitFieldModel(points, grid, truth, o).field_from_robot.t - truth.t).norm();
  CHECK(half_off < 0.6 * centerline_off);
  o.edge_share = 1;
  const ModelFit fit = fitFieldModel(points, grid, truth, o);
  const double edge_off = (fit.field_from_robot.t - truth.t).norm();
  std::printf(
      "far lines' robot-facing edges alone: the pose %.2f cm off, %.2f cm at edge_share 0.5, "
      "%.2f cm fitted to the edges\n",
      100 * centerline_off, 100 * half_off, 100 * edge_off);
  CHECK(centerline_off > 0.02);  // a third of the half-width or more
  CHECK(edge_off < 0.005);
  CHECK(std::abs(wrapAngle(fit.field_from_robot.theta - truth.theta)) < 0.1 * M_PI / 180);
  o.edge_share = 1.5;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("edge_share"));
}

TEST_CASE("the model fit keeps its pose among outliers and scores a wrong pose low") {
  const FieldModel field = mslField();
  const NearestLineGrid grid(field);
  const Pose2 truth(4.0, -3.0, -2.0);
  std::vector<Eigen::Vector2d> points = samplePoints(seenLines(field, truth, 7.0), 0.25);
  const std::size_t on_lines = points.size();
  // A third more points strewn anywhere within 7 m: robots, goals, shadows.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-7.0, 7.0);
  while (points.size() < on_lines * 4 / 3) points.emplace_back(u(rng), u(rng));
  const ModelFitOptions o;
  const ModelFit fit =
      fitFieldModel(points, grid, Pose2(truth.x() - 0.1, truth.y() + 0.1, truth.theta + 0.02), o);
  CHECK((fit.field_from_robot.t - truth.t).norm() < 0.01);
  CHECK(std::abs(wrapAngle(fit.field_from_robot.theta - truth.theta)) < 0.2 * M_PI / 180);
  CHECK(fit.inlier_fraction > 0.7);
  // A metre off, most points miss the lines.
  // Scored together with the truth, each pose is scored as alone.
  const std::vector<int> counts =
      countInliers(points, grid, {Pose2(truth.x() + 1.0, truth.y(), truth.theta), truth}, o);
  CHECK(counts[0] < fit.inliers / 2);
  CHECK(counts[1] == countInliers(points, grid, {truth}, o)[0]);
}

TEST_CASE("the straight lines alone give a hypothesis at the pose") {
  const FieldModel field = mslField();
  // Far from the center circle: near a goal, in a corner, on a touch line.
  for (const Pose2& truth : {Pose2(9.5, 1.0, 2.5), Pose2(-9.8, -5.7, -0.4), Pose2(3.0, 6.0, 1.2)}) {
    const std::vector<HoughSegment> kept = seenLines(field, truth, 6.0);
    const PrincipalAngles principal = findPrincipalAngles(kept, PrincipalAngleOptions{});
    REQUIRE(principal.ok);
    const std::vector<Pose2> hypotheses =
        lineHypotheses(kept, principal, field, LineHypothesisOptions{});
    CHECK(hypotheses.size() == 8);  // 2 headings x 4 peaks
    PoseErrors best{1e9, 1e9};      // folded over the center symmetry (scoring.hpp)
    for (const Pose2& h : hypotheses) {
      const PoseErrors e = scoreFrame(truth, h).folded;
      if (e.position_m < best.position_m) best = e;
    }
    INFO("truth " << truth.x() << ", " << truth.y() << ", " << truth.theta);
    // Within a vote cell of the truth (exact lines: the cells are the only error).
    CHECK(best.position_m < 0.2);
    CHECK(best.heading_deg < 1e-4);
  }
}

TEST_CASE("bad model fit and line hypothesis options say what is wrong") {
  ModelFitOptions o;
  o.inlier_base_m = 0;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("'inlier_base_m' = 0"));
  LineHypothesisOptions l;
  l.peaks_per_heading = 0;
  CHECK_THROWS_WITH(l.check(), Catch::Contains("'peaks_per_heading' = 0"));
}

TEST_CASE(
    "line support: the lines in view support the pose, not one a metre off; hidden ones do not "
    "count") {
  const FieldModel field = mslField();
  const Pose2 truth(-6.3, 2.1, 0.7);
  const std::vector<HoughSegment> seen = seenLines(field, truth, 7.0);
  const std::vector<ModelLinePoint> model = modelLinePoints(field, 0.25);
  const ModelFitOptions o;
  const auto everywhere = [](const Eigen::Vector2d&) { return true; };
  const LineSupport right = lineSupport(model, seen, truth, everywhere, 0.3, o);
  CHECK(right.in_view > 40);
  CHECK(right.share > 0.95);
  const Pose2 off(truth.x() + 0.7, truth.y() - 0.7, truth.theta + 10 * M_PI / 180);
  CHECK(lineSupport(model, seen, off, everywhere, 0.3, o).share < 0.5);
  // A robot hides everything ahead (robot x > 0): those segments are gone, and the lines
  // there, out of clear view, do not count against the pose.
  std::vector<HoughSegment> behind;
  for (const HoughSegment& s : seen) {
    if (s.floor.a_m.x() < 0 && s.floor.b_m.x() < 0) behind.push_back(s);
  }
  const LineSupport half = lineSupport(
      model, behind, truth, [](const Eigen::Vector2d& p) { return p.x() < 0; }, 0.3, o);
  CHECK(half.in_view < right.in_view);
  CHECK(half.share > 0.9);
  CHECK(lineSupport(model, behind, truth, everywhere, 0.3, o).share < half.share - 0.2);
}

TEST_CASE(
    "lines beyond the field: straight lines along the axes on the run-off count, others not") {
  const NearestLineGrid grid(mslField());  // 22 x 14 m, border 1.5 m
  const Pose2 pose(10.0, 0.0, 0.0);        // 1 m before the goal line x = 11
  const ModelFitOptions o;
  const auto along = [&](double field_x, double turn_deg) {
    const double t = turn_deg * M_PI / 180;
    const Eigen::Vector2d mid(field_x - pose.x(), 3.0);  // robot frame (heading 0)
    const Eigen::Vector2d half(0.5 * std::sin(t), 0.5 * std::cos(t));
    return houghParameters({mid - half, mid + half, 0});
  };
  // 1 m along y on the run-off, 0.8 m behind the goal line: four sample points.
  const LinesBeyond beyond = linesBeyondField({along(11.8, 0)}, grid, pose, o);
  CHECK(beyond.points == 4);
  // Where: 0.8 m beyond the +x goal line (x = 11), every point.
  CHECK(beyond.median_outside_m == Approx(0.8).margin(1e-9));
  CHECK(beyond.side == "+x goal line");
  CHECK(linesBeyondField({along(-11.8, 0)}, grid, pose, o).side == "-x goal line");
  CHECK(linesBeyondField({along(11.8, 30)}, grid, pose, o).points == 0);      // across the axes
  CHECK(linesBeyondField({along(13.0, 0)}, grid, pose, o).points == 0);       // beyond the border
  CHECK(linesBeyondField({along(11.0, 0)}, grid, pose, o).points == 0);       // on the goal line
  const LinesBeyond none = linesBeyondField({along(9.0, 0)}, grid, pose, o);  // on the field
  CHECK(none.points == 0);
  CHECK(none.side.empty());
  // A lab that declares the carpet's edge 0.8 m out expects that line, not one 0.4 m further.
  FieldSpec lab = mslField().spec();
  lab.run_off_edges_m = {0.8};
  const NearestLineGrid lab_grid{FieldModel(lab)};
  CHECK(linesBeyondField({along(11.8, 0)}, lab_grid, pose, o).points == 0);
  CHECK(linesBeyondField({along(12.2, 0)}, lab_grid, pose, o).points == 4);
}

TEST_CASE("lines near the robot are admitted when they lie on a line at the pose, streaks not") {
  const NearestLineGrid grid(mslField());
  const Pose2 pose(0.08, -3.0, 0.4);  // 8 cm beside the center line x = 0, turned 23 degrees
  const Pose2 robot_from_field = pose.inverse();
  const ModelFitOptions o;
  const auto segment = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return houghParameters({robot_from_field * a, robot_from_field * b, 0});
  };
  HoughSegments h;
  // The center line's edge from 0.8 m to 2.5 m ahead: on a line all along.
  h.rejected.emplace_back(segment({0.06, -2.2}, {0.06, -0.5}), HoughRejection::kThroughRobot);
  // A streak through the robot across the center line: its ends are 0.7 m and more from
  // any line.
  h.rejected.emplace_back(segment({-0.8, -2.6}, {1.0, -3.4}), HoughRejection::kThroughRobot);
  // Across the center line, both ends near it (7 cm either side): a crossing, not one line.
  h.rejected.emplace_back(segment({-0.07, -1.5}, {0.07, -1.5}), HoughRejection::kThroughRobot);
  // On a line, but rejected for another reason: left alone.
  h.rejected.emplace_back(segment({0.0, 1.0}, {0.0, 4.0}), HoughRejection::kTooLong);
  REQUIRE(h.rejected[0].first.distance_m < 0.3);
  REQUIRE(h.rejected[1].first.distance_m < 0.3);
  CHECK(admitNearLines(&h, grid, pose, o) == 1);
  REQUIRE(h.kept.size() == 1);
  CHECK(h.kept[0].floor.a_m.isApprox(robot_from_field * Eigen::Vector2d(0.06, -2.2)));
  REQUIRE(h.rejected.size() == 3);
  CHECK(h.rejected[2].second == HoughRejection::kTooLong);
  // At a pose 0.4 m off along x the same edge lies on no line: not admitted.
  HoughSegments off;
  off.rejected.emplace_back(segment({0.06, -2.2}, {0.06, -0.5}), HoughRejection::kThroughRobot);
  CHECK(admitNearLines(&off, grid, Pose2(pose.x() + 0.4, pose.y(), pose.theta), o) == 0);
}
