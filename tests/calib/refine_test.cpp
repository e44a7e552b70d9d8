// The self-calibration's fit (calib/refine.hpp) on synthetic edge pixels: the paint edges
// of a field's lines seen from known poses through a known calibration, with pixel noise
// and stray pixels, fitted from a calibration whose center is off and poses that are off.

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

#include "omnipitch/calib/refine.hpp"
#include "omnipitch/field/field_polylines.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

// Both paint edges of every line within 0.8-6 m of the robot, seen from `pose` through
// `truth`, with Gaussian pixel noise.
// `keep(along, range)`, if given, picks the pieces of line (their direction, field frame)
// and the ranges drawn.
std::vector<Eigen::Vector2d> edgePixels(
    const FieldModel& field, const RadialCalibration& truth, const Pose2& pose, double noise_px,
    std::mt19937& rng, const std::function<bool(const Eigen::Vector2d&, double)>& keep = {}) {
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<Eigen::Vector2d> pixels;
  const double half = field.lineWidth() / 2;
  for (const std::vector<Eigen::Vector2d>& line : fieldPolylines(field, 0.05)) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d along = (line[i + 1] - line[i]).normalized();
      const Eigen::Vector2d normal(-along.y(), along.x());
      for (const double side : {-half, half}) {
        const Eigen::Vector2d robot = pose.inverse() * (line[i] + side * normal);
        if (robot.norm() < 0.8 || robot.norm() > 6.0) continue;
        if (keep && !keep(along, robot.norm())) continue;
        const std::optional<Eigen::Vector2d> p = truth.floorToPixel(robot);
        if (p) pixels.push_back(*p + Eigen::Vector2d(noise(rng), noise(rng)));
      }
    }
  }
  return pixels;
}

// `count` pixels anywhere in the outer 70 % of the calibration's reach.
std::vector<Eigen::Vector2d> strayPixels(const RadialCalibration& truth, std::size_t count,
                                         std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector2d> pixels;
  for (std::size_t k = 0; k < count; ++k) {
    const double rho = truth.maxRadiusPx() * (0.3 + 0.7 * unit(rng)), a = 2 * M_PI * unit(rng);
    pixels.push_back(truth.center() + rho * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return pixels;
}

}  // namespace

TEST_CASE("refine: center, polynomial and poses come back from a start 11 px and 25 cm off") {
  const FieldModel field(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  const NearestLineGrid grid(field);
  const OmniCamera camera(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  const RadialCalibration truth = calibrateCamera(camera).calibration;
  const RadialCalibration start(truth.center() + Eigen::Vector2d(10, -5), truth.maxRadiusPx(),
                                truth.coefficients());
  std::mt19937 rng(14);
  std::vector<RefineFrame> frames;
  const std::vector<Pose2> poses = {
      {-6.0, -3.0, 0.3}, {-1.0, 2.5, 1.4}, {2.0, -1.0, -2.0}, {7.0, 4.0, 2.6}, {4.0, -5.0, -0.7}};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // A fifth of the pixels strays (robots, people, the carpet's edge).
    std::vector<Eigen::Vector2d> pixels = edgePixels(field, truth, poses[i], 0.3, rng);
    const std::vector<Eigen::Vector2d> strays = strayPixels(truth, pixels.size() / 4, rng);
    pixels.insert(pixels.end(), strays.begin(), strays.end());
    const Pose2 off(poses[i].x() + 0.2, poses[i].y() - 0.15, poses[i].theta + 0.03);
    frames.push_back({"frame " + std::to_string(i), pixels, off});
  }
  const RefineResult r = refineCalibration(start, grid, frames);
  CHECK(r.converged);
  CHECK((r.calibration.center() - truth.center()).norm() < 0.3);
  for (double d = 1.0; d <= 6.0; d += 0.5) {
    const Eigen::Vector2d floor(d, 0.0);
    const std::optional<Eigen::Vector2d> pixel = truth.floorToPixel(floor);
    REQUIRE(pixel);
    const std::optional<Eigen::Vector2d> seen = r.calibration.pixelToFloor(*pixel);
    REQUIRE(seen);
    INFO("floor distance " << d << " m");
    CHECK((*seen - floor).norm() < 0.01);
  }
  REQUIRE(r.frames.size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    INFO(r.frames[i].name);
    CHECK((r.frames[i].refined.t - poses[i].t).norm() < 0.01);
    CHECK(std::abs(wrapAngle(r.frames[i].refined.theta - poses[i].theta)) < 0.002);
  }
  // Lines drawn at their paint edges: Canny's blur is none here.
  CHECK(std::abs(r.edge_spread_px) < 0.5);
  CHECK(r.after.median_px < r.before.median_px);
  CHECK(r.after.within_gate > 0.75);
}

TEST_CASE("refine: bad options and frames off the field are refused by name") {
  const FieldModel field(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  const NearestLineGrid grid(field);
  const OmniCamera camera(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  const RadialCalibration c = calibrateCamera(camera).calibration;
  RefineOptions o;
  o.gates_px = {4, 8};
  CHECK_THROWS_WITH(o.check(), Catch::Contains("gates_px"));
  o = {};
  o.fit_center = o.fit_radial = false;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("nothing to fit"));
  CHECK_THROWS_WITH(refineCalibration(c, grid, std::vector<RefineFrame>{}),
                    Catch::Contains("no frames"));
  // A frame whose pixels all lie inside the calibration's smallest radius or off the field.
  const RefineFrame nowhere{"lost", {c.center()}, Pose2(50, 50, 0)};
  CHECK_THROWS_WITH(refineCalibration(c, grid, {nowhere}), Catch::Contains("no frame"));
}

TEST_CASE("refine: poses group by distance and heading, the field's symmetry apart") {
  const std::vector<Pose2> poses = {{0.0, 0.0, 0.0}, {0.2, 0.1, 0.1},   {0.0, 0.0, 0.5},
                                    {1.0, 0.0, 0.0}, {0.1, -0.1, -0.1}, {0.0, 0.0, 2 * M_PI}};
  // 0.22 m and 5.7 deg from the first: one; 29 deg: another; 1 m: another; a full turn: one.
  CHECK(poseGroups(poses) == std::vector<int>{0, 0, 1, 2, 0, 0});
  CHECK(poseGroups({}).empty());
}

TEST_CASE("refine: frames at one pose are degenerate; at several, the jackknife says how far off") {
  const FieldModel field(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  const NearestLineGrid grid(field);
  const OmniCamera camera(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  const RadialCalibration truth = calibrateCamera(camera).calibration;
  const RadialCalibration start(truth.center() + Eigen::Vector2d(4, -3), truth.maxRadiusPx(),
                                truth.coefficients());
  std::mt19937 rng(3);
  const auto framesAt = [&](const std::vector<Pose2>& poses) {
    std::vector<RefineFrame> frames;
    for (std::size_t i = 0; i < poses.size(); ++i)
      frames.push_back(
          {"frame " + std::to_string(i), edgePixels(field, truth, poses[i], 0.3, rng), poses[i]});
    return frames;
  };
  RefineOptions options;
  options.jackknife = true;
  SECTION("one pose") {
    const RefineResult r = refineCalibration(
        start, grid, framesAt({{-1.0, 2.5, 1.4}, {-1.05, 2.5, 1.42}, {-1.0, 2.45, 1.4}}), options);
    CHECK(r.distinct_poses == 1);
    CHECK_THAT(r.degenerate, Catch::Contains("1 distinct pose"));
    CHECK_FALSE(r.uncertainty);
  }
  SECTION("lines of one direction") {
    // Only the lines along the field's x axis are seen (the touch lines, the goal areas'
    // and penalty areas' sides): the center along them is free.
    std::vector<RefineFrame> frames;
    for (const Pose2& p : {Pose2(-6.0, -3.0, 0.3), Pose2(-1.0, 2.5, 1.4), Pose2(2.0, -1.0, -2.0),
                           Pose2(7.0, 4.0, 2.6)}) {
      frames.push_back({"frame",
                        edgePixels(field, truth, p, 0.3, rng,
                                   [](const Eigen::Vector2d& along, double) {
                                     return std::abs(along.x()) > 0.999;
                                   }),
                        p});
    }
    const RefineResult r = refineCalibration(start, grid, frames, options);
    INFO(r.degenerate);
    CHECK(r.minor_direction_share < kMinMinorDirectionShare);
    CHECK_THAT(r.degenerate, Catch::Contains("one direction"));
  }
  SECTION("nothing seen beyond 2 m") {
    // Poses near corners, the penalty areas and the center line, lines 0.5-1.5 m away.
    std::vector<RefineFrame> frames;
    for (const Pose2& p : {Pose2(-10.0, -6.0, 0.3), Pose2(-9.5, 2.5, 1.4), Pose2(0.5, 6.0, -2.0),
                           Pose2(10.0, 5.5, 2.6), Pose2(9.5, -2.5, -0.7)}) {
      frames.push_back(
          {"frame",
           edgePixels(field, truth, p, 0.3, rng,
                      [](const Eigen::Vector2d&, double range) { return range < 1.9; }),
           p});
    }
    const RefineResult r = refineCalibration(start, grid, frames, options);
    INFO(r.degenerate);
    CHECK(r.far_pixels < kMinFarPixels);
    CHECK_THAT(r.degenerate, Catch::Contains("beyond 2 m"));
    // The center alone needs no far pixels.
    RefineOptions center_only = options;
    center_only.fit_radial = false;
    CHECK(refineCalibration(start, grid, frames, center_only).degenerate.empty());
  }
  SECTION("five poses") {
    const RefineResult r = refineCalibration(start, grid,
                                             framesAt({{-6.0, -3.0, 0.3},
                                                       {-1.0, 2.5, 1.4},
                                                       {2.0, -1.0, -2.0},
                                                       {7.0, 4.0, 2.6},
                                                       {4.0, -5.0, -0.7}}),
                                             options);
    CHECK(r.distinct_poses == 5);
    CHECK(r.degenerate.empty());
    CHECK(r.far_pixels >= kMinFarPixels);
    CHECK(r.minor_direction_share > 0.2);
    REQUIRE(r.uncertainty);
    CHECK(r.uncertainty->poses == 5);
    // The true error lies within a few of the jackknife's standard deviations, and both are
    // small: 0.3 px of pixel noise on thousands of edge pixels.
    const Eigen::Vector2d off = r.calibration.center() - truth.center();
    const Eigen::Vector2d sd = r.uncertainty->center_sd_px;
    INFO("center off " << off.transpose() << " px, sd " << sd.transpose() << " px");
    CHECK(sd.x() < 0.3);
    CHECK(sd.y() < 0.3);
    CHECK(std::abs(off.x()) < 4 * sd.x() + 0.05);
    CHECK(std::abs(off.y()) < 4 * sd.y() + 0.05);
    REQUIRE(r.uncertainty->distances.size() == 6);
    for (const RefineUncertainty::Distance& d : r.uncertainty->distances) CHECK(d.sd_m < 0.01);
  }
}
