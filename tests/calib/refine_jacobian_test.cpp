// The fit's own Jacobians (calib/src/refine_problem.hpp, private to calib) against Ceres'
// numeric derivatives, residual by residual.
//
// Ceres brings glog, whose CHECK is not Catch's: this file uses Catch's prefixed macros and
// is compiled on its own, outside the unity batches (tests/calib/CMakeLists.txt).

#include <ceres/gradient_checker.h>

#define CATCH_CONFIG_PREFIX_ALL
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "omnipitch/field/field_polylines.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "refine_problem.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

struct LinePixel {
  Eigen::Vector2d pixel;
  bool straight;  // on a straight line (a polyline of two points), not an arc
};

// Points along every line's centerline within 0.8-6 m of the robot, seen from `pose`
// through `truth`, every 5 cm.
std::vector<LinePixel> linePixels(const FieldModel& field, const RadialCalibration& truth,
                                  const Pose2& pose) {
  std::vector<LinePixel> pixels;
  for (const std::vector<Eigen::Vector2d>& line : fieldPolylines(field, 0.05)) {
    const Eigen::Vector2d along = (line.back() - line.front()).normalized();
    const bool straight =
        line.size() >= 2 && std::all_of(line.begin(), line.end(), [&](const Eigen::Vector2d& q) {
          const Eigen::Vector2d r = q - line.front();
          return std::abs(r.x() * along.y() - r.y() * along.x()) < 1e-9;
        });
    for (const Eigen::Vector2d& q : line) {
      const Eigen::Vector2d robot = pose.inverse() * q;
      if (robot.norm() < 0.8 || robot.norm() > 6.0) continue;
      if (const std::optional<Eigen::Vector2d> p = truth.floorToPixel(robot))
        pixels.push_back({*p, straight});
    }
  }
  return pixels;
}

}  // namespace

CATCH_TEST_CASE("refine: each edge pixel's Jacobian agrees with Ceres' numeric derivatives") {
  using refine_detail::Problem;
  using refine_detail::State;
  const FieldModel field(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  const NearestLineGrid grid(field);
  const OmniCamera camera(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  RadialCalibration truth = calibrateCamera(camera).calibration;
  truth.setTilt(ViewTilt{0.75, 0.01, -0.02});  // so that the tilt's columns are not all 0
  const Pose2 pose(-2.0, 1.5, 0.7);            // the center circle and straight lines in view
  const std::vector<LinePixel> pixels = linePixels(field, truth, pose);
  std::vector<Eigen::Vector2d> points;
  for (const LinePixel& p : pixels) points.push_back(p.pixel);
  RefineOptions options;
  options.fit_tilt = true;
  options.max_pixels_per_frame = static_cast<int>(points.size());  // keep every one
  const Problem problem(truth, grid, {RefineFrame{"frame", points, pose}}, options);
  // Off the truth, so that the residuals are not 0.
  State s = State::at(truth, 1.1, {Pose2(-1.97, 1.52, 0.71)});
  s.center += Eigen::Vector2d(1.5, -0.8);
  const std::vector<const double*> blocks = {&s.spread_px, s.center.data(), s.coeffs.data(),
                                             s.tilt.data(), s.poses[0].data()};

  // The Jacobian holds the residual's pixel scale sigma (refine.hpp) constant, a
  // Gauss-Newton weight: sigma moves with the center (the pixel's radius), the heading and,
  // on an arc, with the floor point (the arc's normal turns with it). On straight lines the
  // columns of the polynomial, the tilt, the translation and the spread are then exact, and
  // the center's and the heading's within kSigmaHeld (9.5 % at the worst pixel measured).
  // On arcs the neglected part is larger (a column off by up to 1.6 times, at the center
  // circle's pixels 1-1.5 px from it): not checked here, a known approximation of the fit,
  // whose steps are accepted on the exact loss all the same.
  constexpr double kRelativePrecision = 1e-5;  // Ridders' extrapolation: ~1e-10 where smooth
  constexpr double kSigmaHeld = 0.12;
  constexpr double kZeroSlope = 1e-2;  // px per unit: slopes under it are compared absolutely
  // Not smooth: near the centerline (d = 0), the distance's kink; where two lines are
  // about equally near (a corner) the nearest one changes within a numeric step.
  constexpr double kNearKinkPx = 0.5;
  ceres::NumericDiffOptions numeric;
  // Steps from 1e-7 of each parameter (Ceres' default 1e-2 moves a coefficient of 1500 by 15).
  numeric.ridders_relative_initial_step_size = 1e-7;

  int checked = 0, exact = 0, within = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    for (const bool edges : {false, true}) {
      const refine_detail::Observation ob =
          problem.observe(refine_detail::Unknowns::of(s, 0), pixels[i].pixel, edges);
      const double centerline_px =
          ob.residual_px + (edges ? std::hypot(ob.half_px, s.spread_px) : 0.0);
      if (!pixels[i].straight || !ob.valid || centerline_px < kNearKinkPx) continue;
      const Problem::EdgeResidual cost(problem, pixels[i].pixel, static_cast<int>(s.coeffs.size()),
                                       edges);
      ceres::GradientChecker checker(
          &cost, static_cast<std::vector<const ceres::Manifold*>*>(nullptr), numeric);
      ceres::GradientChecker::ProbeResults result;
      checker.Probe(blocks.data(), kRelativePrecision, &result);
      double held = 0, all = 0;  // worst relative error: columns sigma does not move, all
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        for (Eigen::Index c = 0; c < result.jacobians[b].cols(); ++c) {
          const double num = result.numeric_jacobians[b](0, c);
          const double error =
              std::abs(result.jacobians[b](0, c) - num) / std::max(std::abs(num), kZeroSlope);
          const bool through_sigma = b == 1 || (b == 4 && c == 2);  // the center, the heading
          if (!through_sigma) held = std::max(held, error);
          all = std::max(all, error);
        }
      }
      ++checked;
      if (held < kRelativePrecision) ++exact;
      if (all < kSigmaHeld) ++within;
    }
  }
  CATCH_INFO(checked << " residuals on straight lines: " << exact << " exact, " << within
                     << " within " << kSigmaHeld);
  CATCH_REQUIRE(checked > 300);
  // A few residuals may sit where the nearest line changes (corners): 2 % at most.
  CATCH_CHECK(exact >= 0.98 * checked);
  CATCH_CHECK(within >= 0.98 * checked);
}
