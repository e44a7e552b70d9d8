// The renderer's CPU tables, without a GL context: each floor sample against the camera
// model's forward projection (an independent path: Newton on the exact reflection, or the
// closed form), the footprints against the geometry, and the cube faces and the warp's
// disk against every ray.

#include "sample_tables.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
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
    CHECK(cubeFace(d, false, &s, &u) == face);
    CHECK(cubeFace(d, true, &s, &u) == face);
    CHECK(s == 0.5f);
    CHECK(u == 0.5f);
  }
  // Square faces are the cube map's: OpenGL 4.5 table 8.19 (major axis, sc, tc) written out.
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3f d = Eigen::Vector3f(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3f a = d.cwiseAbs();
    float sc = 0, tc = 0, ma = 0;
    int face = 0;
    if (a.x() > a.y() && a.x() > a.z()) {
      face = d.x() > 0 ? 0 : 1;
      sc = d.x() > 0 ? -d.z() : d.z(), tc = -d.y(), ma = a.x();
    } else if (a.y() > a.z()) {
      face = d.y() > 0 ? 2 : 3;
      sc = d.x(), tc = d.y() > 0 ? d.z() : -d.z(), ma = a.y();
    } else {
      face = d.z() > 0 ? 4 : 5;
      sc = d.z() > 0 ? d.x() : -d.x(), tc = -d.y(), ma = a.z();
    }
    float s = 0, u = 0;
    REQUIRE(cubeFace(d, false, &s, &u) == face);
    CHECK(std::abs(s - 0.5f * (sc / ma + 1.0f)) < 1e-6f);
    CHECK(std::abs(u - 0.5f * (tc / ma + 1.0f)) < 1e-6f);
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
      const FaceUse& use = t.faces()[static_cast<std::size_t>(cubeFace(d, false, &s, &u))];
      REQUIRE(use.used);
      // Inside the face's rectangle, with the margin for filtering to spare where the
      // rectangle does not end at the face's edge.
      const double x = s * use.width, y = u * use.height;
      constexpr int m = SampleTables::kMarginTexels - 1;
      CHECK((x >= use.x0 + m || (use.x0 == 0 && x >= 0)));
      CHECK((x <= use.x1 - m || (use.x1 == use.width && x <= use.width)));
      CHECK((y >= use.y0 + m || (use.y0 == 0 && y >= 0)));
      CHECK((y <= use.y1 - m || (use.y1 == use.height && y <= use.height)));
      CHECK((Eigen::Vector2d(i + 0.5, j + 0.5) - t.diskCenter()).norm() <= t.diskRadius());
    }
  }
  CHECK(seen > t.width() * t.height() / 4);
  // The rays near the image's center look down at the floor under the robot.
  CHECK(t.faces()[5].used);
}

TEST_CASE(
    "fitted cube faces as fine as their samples: a texel or more each step, side columns 2 x rim") {
  // Of the default mirror the side faces need their rows for the rim's elevation and their
  // columns for its azimuth: at a face's middle a texel spans 2 / columns of tan(azimuth),
  // a sample on the rim 1 / radius, so the columns are twice the rim's radius (364
  // samples), in steps of 64: 768; the rows and the face under the robot as many as the
  // samples' steps need, capped at the face size asked for.
  const OmniCamera camera(defaultMirror());
  const int face_px = 1920;
  const SampleTables t(camera, 1, face_px, /*fitted=*/true);
  const double rim = t.diskRadius() - 1.0;  // the disk reaches one sample past the rim
  for (int f = 0; f < 4; ++f) {
    const FaceUse& side = t.faces()[static_cast<std::size_t>(f)];
    INFO("face " << f);
    REQUIRE(side.used);
    CHECK(side.width == 64 * static_cast<int>(std::ceil(2.0 * rim / 64.0)));
    CHECK(side.height > 2 * side.width);  // elevation at the rim is the finer
    CHECK(side.height <= face_px);
  }
  CHECK(t.faces()[5].width <= t.faces()[0].width);
  CHECK(t.layerWidth() == t.faces()[0].width);
  // Each sample whose right and lower neighbours fall on its face moves one texel or more
  // along each of the face's axes to one of them (the faces' texels at least as fine as
  // the samples), checked from the rays themselves.
  const auto ray = [&](int i, int j) -> std::optional<Eigen::Vector3f> {
    const std::size_t k = static_cast<std::size_t>(j) * t.width() + i;
    if (t.rays()[4 * k + 3] == 0.0f) return std::nullopt;
    return Eigen::Vector3f(t.rays()[4 * k], t.rays()[4 * k + 1], t.rays()[4 * k + 2]);
  };
  int checked = 0, coarse = 0;
  for (int j = 0; j + 1 < t.height(); ++j) {
    for (int i = 0; i + 1 < t.width(); ++i) {
      const auto d = ray(i, j), right = ray(i + 1, j), below = ray(i, j + 1);
      if (!d || !right || !below) continue;
      float s = 0, u = 0;
      const int f = cubeFace(*d, true, &s, &u);
      const FaceUse& use = t.faces()[static_cast<std::size_t>(f)];
      const Eigen::Vector2d texel(s * use.width, u * use.height);
      Eigen::Vector2d most = Eigen::Vector2d::Zero();
      bool same_face = true;
      for (const Eigen::Vector3f& n : {*right, *below}) {
        float sn = 0, un = 0;
        same_face = same_face && cubeFace(n, true, &sn, &un) == f;
        most = most.cwiseMax((Eigen::Vector2d(sn * use.width, un * use.height) - texel).cwiseAbs());
      }
      if (!same_face || use.height == face_px) continue;  // capped: coarser by request
      ++checked;
      coarse += most.minCoeff() < 1.0 - 1e-3 ? 1 : 0;
    }
  }
  CHECK(checked > t.width() * t.height() / 4);
  CHECK(coarse == 0);
}
