// The exact-reflection path of OmniCamera: agreement with the closed form at the ideal
// mounting, and the effect of each kind of misalignment against hand-derived geometry.

#include <catch2/catch.hpp>

#include <cmath>

#include "mirror_test_util.hpp"
#include "omnipitch/mirror/omni_camera.hpp"

using namespace omnipitch;

namespace {
constexpr double kAgreePx = 1e-6;            // two exact models of one mirror
constexpr double kNewtonRoundTripPx = 1e-6;  // Newton inversion converges far below this

double focalHalfDistance(const MirrorSpec& s) { return std::hypot(s.a_m, s.b_m); }
}  // namespace

TEST_CASE("exact reflection equals the closed form at zero misalignment") {
  const OmniCamera cam(test::defaultMirror());
  for (const Eigen::Vector2d& px : test::ringPixels(cam)) {
    const std::optional<Ray> exact = cam.backProjectExact(px);
    const std::optional<Eigen::Vector3d> ideal = cam.backProjectIdeal(px);
    INFO("pixel " << px.transpose());
    REQUIRE(exact);
    REQUIRE(ideal);
    // Same direction, and the exact ray starts on the ideal ray through the viewpoint.
    CHECK((exact->direction - *ideal).norm() < 1e-9);
    const Eigen::Vector3d w = exact->origin - cam.viewpoint();
    CHECK((w - w.dot(*ideal) * *ideal).norm() < 1e-12);
  }
  for (const double dist : {0.0, 0.3, 1.0, 3.0, 8.0, 20.0}) {
    for (const double z : {0.0, 0.5}) {
      for (int k = 0; k < 12; ++k) {
        const double phi = 2.0 * M_PI * k / 12 + 0.05;
        const Eigen::Vector3d p(dist * std::cos(phi), dist * std::sin(phi), z);
        const auto exact = cam.projectExact(p);
        const auto ideal = cam.projectIdeal(p);
        INFO("point " << p.transpose());
        REQUIRE(exact.has_value() == ideal.has_value());
        if (exact) CHECK((*exact - *ideal).norm() < kAgreePx);
      }
    }
  }
}

TEST_CASE("a principal point offset shifts the whole image by that offset") {
  MirrorSpec s = test::defaultMirror();
  s.mounting.principal_offset_px = {2.5, -1.25};
  const OmniCamera shifted(s);
  const OmniCamera ideal(test::defaultMirror());
  for (const double dist : {0.5, 2.0, 6.0}) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d floor = dist * Eigen::Vector2d(std::cos(k * 0.8), std::sin(k * 0.8));
      const auto a = shifted.floorToPixel(floor);
      const auto b = ideal.floorToPixel(floor);
      REQUIRE(a);
      REQUIRE(b);
      CHECK((*a - *b - s.mounting.principal_offset_px).norm() < kAgreePx);
    }
  }
}

TEST_CASE("a camera off the focus sees the floor where the reflection law puts it") {
  // Hand-traced: the camera's optical axis ray (the principal-point pixel) runs
  // vertically at x = e, meets the sheet at z = a sqrt(1 + e^2 / b^2) and reflects about
  // the normal (-x/b^2, 0, z/a^2).
  const double e = GENERATE(0.0002, 0.001, 0.003);  // metres
  MirrorSpec s = test::defaultMirror();
  s.mounting.camera_offset_m = {e, 0.0, 0.0};
  const OmniCamera cam(s);
  const double a = s.a_m, b = s.b_m, c = focalHalfDistance(s), h = s.viewpoint_height_m;
  const double z = a * std::sqrt(1 + e * e / (b * b));
  const Eigen::Vector3d n = Eigen::Vector3d(-e / (b * b), 0, z / (a * a)).normalized();
  const Eigen::Vector3d up(0, 0, 1);
  const Eigen::Vector3d r = up - 2 * up.dot(n) * n;
  const double hit_height = h - c + z;
  const Eigen::Vector2d expected(e + hit_height * r.x() / -r.z(), 0.0);

  const std::optional<Eigen::Vector2d> seen = cam.pixelToFloor(cam.center());
  REQUIRE(seen);
  CHECK((*seen - expected).norm() < 1e-9);
  // And projecting that floor point lands on the principal point.
  const auto px = cam.floorToPixel(expected);
  REQUIRE(px);
  CHECK((*px - cam.center()).norm() < kNewtonRoundTripPx);
}

TEST_CASE("a tilted mirror moves the image by the first-order amount") {
  // Tilting the mirror by delta about its viewpoint, top towards azimuth alpha, turns the
  // surface near the vertex: the principal-point ray then meets the sheet off its axis at
  // (a - c) delta and reflects with slope 2 delta (1 - a (c - a) / b^2). It reaches the floor
  // from the vertex height h - (c - a) at azimuth alpha + pi. Second-order terms are
  // O(delta^2): under 2 % of the shift at 1 degree.
  const double tilt_deg = GENERATE(0.5, 1.0);
  const double azimuth = GENERATE(0.0, 0.7, 2.0);
  MirrorSpec s = test::defaultMirror();
  s.mounting.tilt_rad = tilt_deg * M_PI / 180;
  s.mounting.tilt_azimuth_rad = azimuth;
  const OmniCamera tilted(s);
  const OmniCamera ideal(test::defaultMirror());
  const double a = s.a_m, b = s.b_m, c = focalHalfDistance(s), h = s.viewpoint_height_m;
  const double delta = s.mounting.tilt_rad;
  const double dist = (h - (c - a)) * 2 * delta * (1 - a * (c - a) / (b * b));
  const Eigen::Vector2d predicted = -dist * Eigen::Vector2d(std::cos(azimuth), std::sin(azimuth));

  const auto px_tilted = tilted.floorToPixel(predicted);
  const auto px_ideal = ideal.floorToPixel(predicted);
  REQUIRE(px_tilted);
  REQUIRE(px_ideal);
  const double shift_px = (*px_ideal - ideal.center()).norm();
  INFO("tilt " << tilt_deg << " deg: predicted shift " << shift_px << " px, residual "
               << (*px_tilted - tilted.center()).norm() << " px");
  CHECK(shift_px > 1.0);  // the tilt really moves the image
  CHECK((*px_tilted - tilted.center()).norm() < 0.02 * shift_px);
}

TEST_CASE("non-ideal mountings still round-trip through Newton's projection") {
  MirrorSpec s = test::defaultMirror();
  s.mounting.tilt_rad = 1.5 * M_PI / 180;
  s.mounting.tilt_azimuth_rad = 0.4;
  s.mounting.camera_offset_m = {0.002, -0.001, 0.001};
  s.mounting.principal_offset_px = {1.0, 0.5};
  const OmniCamera cam(s);
  int checked = 0;
  for (const Eigen::Vector2d& px : test::ringPixels(cam)) {
    const auto floor = cam.pixelToFloor(px);
    if (!floor) continue;  // the rim ring may leave the (moved) mirror
    const auto back = cam.floorToPixel(*floor);
    INFO("pixel " << px.transpose() << " floor " << floor->transpose());
    REQUIRE(back);
    CHECK((*back - px).norm() < kNewtonRoundTripPx);
    ++checked;
  }
  CHECK(checked > 200);
}
