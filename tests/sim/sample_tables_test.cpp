// The renderer's CPU tables, without a GL context: each floor sample against the camera
// model's forward projection (an independent path: Newton on the exact reflection, or the
// closed form), the footprints against the geometry, and the cube faces and the warp's
// disk against every ray.

#include "sample_tables.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "omnipitch/mirror/mirror_spec.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

constexpr double kProjectionPx = 1e-3;  // two numerical paths through the same optics

MirrorSpec defaultMirror() {
  return loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json"));
}

// The floor sample nearest the pixel ray at floor distance `distance_m` along +x.
std::size_t sampleAt(const SampleTables& t, const OmniCamera& camera, double distance_m) {
  const std::optional<Eigen::Vector2d> px = camera.floorToPixel({distance_m, 0.0});
  REQUIRE(px);
  const int i = static_cast<int>(std::lround(px->x())), j = static_cast<int>(std::lround(px->y()));
  return static_cast<std::size_t>(j) * t.width() + i;
}

}  // namespace

TEST_CASE("every floor sample lies where the camera model projects it, ideal or tilted") {
  MirrorSpec spec = defaultMirror();
  const bool tilted = GENERATE(false, true);
  if (tilted) spec.mounting.tilt_rad = 1.5 * M_PI / 180;  // exact reflection: no single viewpoint
  const OmniCamera camera(spec);
  const int ss = 2;
  const SampleTables t(camera, ss, 512);
  REQUIRE(t.width() == spec.width * ss);
  REQUIRE(t.height() == spec.height * ss);
  int checked = 0;
  for (int j = 0; j < t.height(); j += 13) {
    for (int i = 0; i < t.width(); i += 17) {
      const std::size_t k = static_cast<std::size_t>(j) * t.width() + i;
      if (t.floor()[4 * k + 2] <= 0.0f) continue;  // no floor seen
      const Eigen::Vector3d p(t.floor()[4 * k], t.floor()[4 * k + 1], 0.0);
      if (p.head<2>().norm() > 20.0) continue;  // near the horizon floats lose the pixel
      const std::optional<Eigen::Vector2d> px = camera.project(p);
      REQUIRE(px);
      const Eigen::Vector2d expected((i + 0.5) / ss - 0.5, (j + 0.5) / ss - 0.5);
      INFO("sample " << i << ", " << j << " floor " << p.transpose());
      CHECK((*px - expected).norm() < kProjectionPx * (1.0 + p.norm()));
      // The distance is the viewpoint's (the ideal mounting's) to the floor point.
      if (!tilted)
        CHECK(t.floor()[4 * k + 2] == Approx((p - camera.viewpoint()).norm()).epsilon(1e-5));
      ++checked;
    }
  }
  CHECK(checked > 1000);
}

TEST_CASE("a floor sample's footprint is its step to the next sample, growing with distance") {
  const OmniCamera camera(defaultMirror());
  const SampleTables t(camera, 1, 512);
  double last = 0.0;
  for (const double d : {1.0, 2.0, 4.0, 8.0}) {
    const std::size_t k = sampleAt(t, camera, d);
    const double footprint = t.floor()[4 * k + 3];
    INFO("at " << d << " m: " << footprint << " m");
    // One pixel's step: the radial resolution brackets it (tangential is finer).
    const std::optional<GroundResolution> g = camera.groundResolution(d);
    REQUIRE(g);
    CHECK(footprint == Approx(g->radial_cm_per_px / 100).epsilon(0.25));
    CHECK(footprint > last);
    last = footprint;
  }
}

TEST_CASE("cube faces: each axis on its face's middle, every ray inside its face's rectangle") {
  const std::pair<Eigen::Vector3f, int> axes[] = {{{1, 0, 0}, 0}, {{-1, 0, 0}, 1},
                                                  {{0, 1, 0}, 2}, {{0, -1, 0}, 3},
                                                  {{0, 0, 1}, 4}, {{0, 0, -1}, 5}};
  for (const auto& [d, face] : axes) {
    float s = -1, u = -1;
    CHECK(cubeFace(d, &s, &u) == face);
    CHECK(s == 0.5f);
    CHECK(u == 0.5f);
  }
  const OmniCamera camera(defaultMirror());
  const int face_px = 512;
  const SampleTables t(camera, 1, face_px);
  int seen = 0;
  for (int j = 0; j < t.height(); ++j) {
    for (int i = 0; i < t.width(); ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * t.width() + i;
      if (t.rays()[4 * k + 3] == 0.0f) continue;
      ++seen;
      const Eigen::Vector3f d(t.rays()[4 * k], t.rays()[4 * k + 1], t.rays()[4 * k + 2]);
      CHECK(std::abs(d.norm() - 1.0f) < 1e-5f);
      float s = 0, u = 0;
      const FaceUse& use = t.faces()[static_cast<std::size_t>(cubeFace(d, &s, &u))];
      REQUIRE(use.used);
      // Inside the face's rectangle, with the margin for filtering to spare where the
      // rectangle does not end at the face's edge.
      const double x = s * face_px, y = u * face_px;
      constexpr int m = SampleTables::kMarginTexels - 1;
      CHECK((x >= use.x0 + m || (use.x0 == 0 && x >= 0)));
      CHECK((x <= use.x1 - m || (use.x1 == face_px && x <= face_px)));
      CHECK((y >= use.y0 + m || (use.y0 == 0 && y >= 0)));
      CHECK((y <= use.y1 - m || (use.y1 == face_px && y <= face_px)));
      CHECK((Eigen::Vector2d(i + 0.5, j + 0.5) - t.diskCenter()).norm() <= t.diskRadius());
    }
  }
  CHECK(seen > t.width() * t.height() / 4);
  // The rays near the image's center look down at the floor under the robot.
  CHECK(t.faces()[5].used);
}
