#include "omnipitch/calib/calibrate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {

const std::string kReal = test::sourcePath("data/real/cnc-lab-2015/");

// The team's center guess (Vision.conf: CameraMY = 322 column, CameraMX = 235 row).
const Eigen::Vector2d kTeamCenter(322, 235);

CalibrationFitOptions carpetOptions() {
  CalibrationFitOptions o;
  o.source = CalibrationSource::kCarpet;
  o.path = kReal + "CarpetCalibImage-nase.png";
  o.rings_m = {1, 1.5, 2, 2.5, 3, 4};
  o.center_px = kTeamCenter;
  o.fit_center = true;
  o.degree = 4;
  return o;
}

CalibrationFitOptions tableOptions(bool fit_center) {
  CalibrationFitOptions o;
  o.source = CalibrationSource::kTable;
  o.path = kReal + "DistanceLookup-nase.txt";
  o.center_px = kTeamCenter;
  o.fit_center = fit_center;
  o.max_distance_m = 8;
  return o;
}

}  // namespace

TEST_CASE("a team's carpet and distance table give one center and the same distances") {
  const CalibrationReport carpet = fitCalibration(carpetOptions());
  const CalibrationReport table = fitCalibration(tableOptions(true));
  for (const CalibrationReport* r : {&carpet, &table}) {
    CHECK(r->center_fitted);
    // Gauss-Newton converges linearly on these samples (about 0.8 per step on the table's
    // 129 000): the table stops at 30 steps with the last under a thousandth of a pixel, a
    // few thousandths from where it would end. A hundredth of a pixel is far below what
    // matters (1 px is about 1 cm of floor at 1 m).
    CHECK(r->center_last_step_px < 0.01);
    // Both sources put the mirror center about 1.7 px above the team's guess.
    CHECK(r->center_px.y() - kTeamCenter.y() == Approx(-1.7).margin(0.5));
    CHECK(std::abs(r->center_px.x() - kTeamCenter.x()) < 1.0);
  }
  // The rings' center and the table's agree to half a pixel.
  CHECK((carpet.center_px - table.center_px).norm() < 0.5);

  // Every ring found, in order, and fitted to 3 cm (a degree-4 polynomial through 7 points).
  REQUIRE(carpet.rings.size() == 6);
  for (std::size_t i = 1; i < carpet.rings.size(); ++i)
    CHECK(carpet.rings[i].radius_px > carpet.rings[i - 1].radius_px);
  CHECK(carpet.samples_dropped == 0);  // a carpet's few samples are all kept
  CHECK(carpet.fit.max_abs_m < 0.03);
  // Nothing is measured inside the first ring: the calibration starts near it.
  const RadialCalibration& c = carpet.fit.calibration;
  CHECK(c.minRadiusPx() > 90.0);
  CHECK(c.minRadiusPx() < carpet.rings.front().radius_px);
  CHECK_FALSE(c.distance(50.0));

  // About the fitted center the table's rms falls to under 2.5 cm (3.8 cm about the team's).
  const CalibrationReport nominal = fitCalibration(tableOptions(false));
  CHECK_FALSE(nominal.center_fitted);
  CHECK(table.fit.rms_m < 0.025);
  CHECK(nominal.fit.rms_m > 1.5 * table.fit.rms_m);
  CHECK(table.samples_read > 10000);
  // The robust refits drop 28 % of the table's pixels (measured: 35 982 of 129 002), those
  // its model does not fit to 5 cm or 3 robust sigmas; most are kept.
  CHECK(table.samples_dropped < table.samples_read / 2);
  CHECK(carpet.converged);
  REQUIRE_FALSE(table.residual_by_distance.empty());
  for (const DistanceBandResidual& band : table.residual_by_distance) {
    CHECK(band.to_m > band.from_m);
    CHECK(band.max_abs_m <= table.fit.max_abs_m + 1e-12);
  }

  // From 1 to 3 m the two give the same floor distance to 5 cm.
  const CalibrationComparison cmp =
      compareCalibrations(carpet.fit.calibration, table.fit.calibration, 5.0);
  CHECK((cmp.shift_px - (table.center_px - carpet.center_px)).norm() < 1e-9);
  int compared = 0;
  for (const CalibrationComparison::Row& row : cmp.rows) {
    if (row.a_m < 1.0 || row.a_m > 3.0) continue;
    ++compared;
    CHECK(std::abs(row.b_m - row.a_m) <= 0.05);
  }
  CHECK(compared >= 10);
  CHECK(std::abs(cmp.largest.b_m - cmp.largest.a_m) >= 0.05);  // they part beyond 3 m
  CHECK(cmp.rows.back().radius_px == cmp.to_px);
}

TEST_CASE("samples with stray values are refitted without them") {
  const OmniCamera cam(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  const auto dir = test::scratchDir("calib_samples");
  const std::string csv = (dir / "samples.csv").string();
  {
    std::ofstream out(csv);
    out << "radius_px,distance_m\n";
    out.precision(12);
    for (int i = 0; i <= 400; ++i) {
      const double d = 0.02 * i;
      // One sample in fifty misread by half a metre.
      out << cam.floorRadiusIdeal(d) << "," << d + (i % 50 == 7 ? 0.5 : 0.0) << "\n";
    }
  }
  CalibrationFitOptions o;
  o.path = csv;
  o.center_px = cam.center();
  o.max_distance_m = 6.0;  // the samples beyond are not read
  const CalibrationReport r = fitCalibration(o);
  CHECK(r.samples_read == 301);  // 0 .. 6 m every 2 cm
  // The misread ones, all of them: none is among the samples kept. (Near the robot a
  // misread sample pulls the first fit, and the 5 good samples next to it go too: the
  // refits never take a sample back.)
  CHECK(r.samples_dropped >= 6);
  CHECK(r.samples_dropped <= 12);
  for (const RadialSample& s : r.fit.samples) {
    const std::optional<Eigen::Vector2d> floor =
        cam.pixelToFloor(cam.center() + Eigen::Vector2d(s.radius_px, 0));
    REQUIRE(floor);
    CHECK(std::abs(s.distance_m - floor->norm()) < 1e-3);  // read right
  }
  CHECK(r.fit.max_abs_m < 0.01);  // the rest fit to a centimetre
  CHECK_FALSE(r.center_fitted);
  CHECK(r.converged);
}

TEST_CASE("calibration fit options say which one is wrong") {
  CalibrationFitOptions o = carpetOptions();
  o.rings_m = {};
  CHECK_THROWS_WITH(o.check(), Contains("rings"));
  o = carpetOptions();
  o.rings_m = {1, 3, 2};
  CHECK_THROWS_WITH(o.check(), Contains("increasing"));
  o = tableOptions(false);
  o.source = CalibrationSource::kSamples;
  o.fit_center = true;
  CHECK_THROWS_WITH(o.check(), Contains("fit_center needs pixels"));
  o = tableOptions(false);
  o.degree = 0;
  CHECK_THROWS_WITH(o.check(), Contains("degree 0"));
  o = tableOptions(false);
  o.max_distance_m = std::nan("");
  CHECK_THROWS_WITH(o.check(), Contains("max_distance_m"));
  o = tableOptions(false);
  o.path = kReal + "missing.txt";
  CHECK_THROWS_WITH(fitCalibration(o), Contains("missing.txt"));
}

TEST_CASE("calibrations whose radii do not overlap cannot be compared") {
  const RadialCalibration a({0, 0}, 100, {0, 1}), b({0, 0}, 300, {0, 1});
  RadialCalibration far = b;
  far.setMinRadiusPx(150);
  CHECK_THROWS_WITH(compareCalibrations(a, far, 10), Contains("do not overlap"));
  CHECK_THROWS_WITH(compareCalibrations(a, b, 0), Contains("step"));
  const CalibrationComparison same = compareCalibrations(a, a, 10);
  CHECK(same.rows.size() == 10);  // 10, 20, ... 90 and the reach, 100
  CHECK(same.largest.b_m == same.largest.a_m);
}
