#include "omnipitch/mirror/omni_camera.hpp"

#include <catch2/catch.hpp>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>

#include <cmath>

#include "mirror_test_util.hpp"

using namespace omnipitch;

namespace {
constexpr double kRoundTripPx = 1e-6;  // closed-form model, only rounding error
constexpr double kRoundTripM = 1e-6;   // same, on the floor
constexpr double kReferencePx = 1e-6;  // two implementations of one formula
}  // namespace

TEST_CASE("unified-model parameters follow from the hyperboloid") {
  const OmniCamera cam(test::defaultMirror());
  const MirrorSpec& s = cam.spec();
  // Geyer-Daniilidis: d = 2c, latus rectum 4p = 2 b^2 / a.
  const double c = std::sqrt(s.a_m * s.a_m + s.b_m * s.b_m);
  const double d = 2 * c;
  const double p = s.b_m * s.b_m / (2 * s.a_m);
  CHECK(cam.xi() == Approx(d / std::sqrt(d * d + 4 * p * p)).epsilon(1e-14));
  CHECK(cam.gammaPx() == Approx(s.focal_px * 2 * p / std::sqrt(d * d + 4 * p * p)).epsilon(1e-14));
  CHECK(cam.horizonRadiusPx() == Approx(cam.gammaPx() / cam.xi()).epsilon(1e-14));
  // The default camera sees the floor out to at least 10 m all around.
  CHECK(cam.floorRangeM() >= 10.0);
  CHECK(cam.rimRadiusPx() <= s.cy);  // the mirror's image fits the frame
}

TEST_CASE("pixel -> ray -> pixel round trip from the center to the rim") {
  const OmniCamera cam(test::defaultMirror());
  for (const Eigen::Vector2d& px : test::ringPixels(cam)) {
    const std::optional<Ray> ray = cam.backProject(px);
    REQUIRE(ray);
    CHECK(std::abs(ray->direction.norm() - 1.0) < 1e-12);
    for (const double t : {0.3, 2.0, 40.0}) {
      const std::optional<Eigen::Vector2d> back = cam.project(ray->origin + t * ray->direction);
      INFO("pixel " << px.transpose() << " t " << t);
      REQUIRE(back);
      CHECK((*back - px).norm() < kRoundTripPx);
    }
  }
}

TEST_CASE("floor -> pixel -> floor round trip out to the floor range") {
  const OmniCamera cam(test::defaultMirror());
  const double range = cam.floorRangeM();
  for (const double dist : {0.0, 1e-9, 0.05, 0.5, 1.0, 2.0, 4.0, 6.0, 10.0, 20.0, 0.999 * range}) {
    for (int k = 0; k < 24; ++k) {
      const double phi = 2.0 * M_PI * k / 24;
      const Eigen::Vector2d floor = dist * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      const std::optional<Eigen::Vector2d> px = cam.floorToPixel(floor);
      INFO("floor " << floor.transpose());
      REQUIRE(px);
      const std::optional<Eigen::Vector2d> back = cam.pixelToFloor(*px);
      REQUIRE(back);
      CHECK((*back - floor).norm() < kRoundTripM * std::max(1.0, dist / 10.0));
      // The closed-form radius formula of the floor (NOTES.md, checked by ray trace).
      CHECK((*px - cam.center()).norm() == Approx(cam.floorRadiusIdeal(dist)).margin(1e-9));
    }
  }
}

TEST_CASE("the ideal model agrees with cv::omnidir::projectPoints") {
  const OmniCamera cam(test::defaultMirror());
  // Floor points, robot-height points and wall points around the robot.
  std::vector<Eigen::Vector3d> points;
  for (const double dist : {0.2, 0.7, 1.5, 3.0, 6.0, 9.0, 14.0}) {
    for (const double z : {0.0, 0.1, 0.4, 0.7}) {
      for (int k = 0; k < 16; ++k) {
        const double phi = 2.0 * M_PI * k / 16 + 0.1;
        points.emplace_back(dist * std::cos(phi), dist * std::sin(phi), z);
      }
    }
  }
  // cv::omnidir is Mei's model with z towards the camera: feed it the reflected vector
  // (x, y, -(z - h)) from the viewpoint (see omni_camera.hpp).
  std::vector<cv::Vec3d> object;
  for (const auto& p : points)
    object.emplace_back(p.x(), p.y(), -(p.z() - cam.spec().viewpoint_height_m));
  const cv::Matx33d k(cam.gammaPx(), 0, cam.spec().cx, 0, cam.gammaPx(), cam.spec().cy, 0, 0, 1);
  const cv::Vec4d distortion(0, 0, 0, 0);
  std::vector<cv::Vec2d> image;
  cv::omnidir::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, cam.xi(),
                             distortion);
  REQUIRE(image.size() == points.size());
  int compared = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::optional<Eigen::Vector2d> px = cam.projectIdeal(points[i]);
    if (!px) continue;
    ++compared;
    CHECK(std::abs(px->x() - image[i][0]) < kReferencePx);
    CHECK(std::abs(px->y() - image[i][1]) < kReferencePx);
  }
  CHECK(compared > static_cast<int>(points.size()) * 3 / 4);
}

TEST_CASE("the model says none where it is not valid") {
  const OmniCamera cam(test::defaultMirror());
  const Eigen::Vector3d v = cam.viewpoint();
  CHECK_FALSE(cam.project(v));                               // the viewpoint itself
  CHECK_FALSE(cam.project(v + Eigen::Vector3d(0, 0, 1)));    // straight up: behind the mirror
  CHECK_FALSE(cam.project(v + Eigen::Vector3d(100, 0, 5)));  // above the horizon, past the rim
  CHECK_FALSE(cam.backProject(cam.center() +
                              Eigen::Vector2d(cam.rimRadiusPx() + 0.5, 0)));  // off the mirror
  CHECK_FALSE(cam.backProject({-1.0, 10.0}));                                 // off the image
  CHECK_FALSE(cam.pixelToFloor({2000.0, 10.0}));
  CHECK(cam.backProject(cam.center() + Eigen::Vector2d(0, cam.rimRadiusPx())));
}

TEST_CASE("pixels beyond the horizon see no floor") {
  // A wider mirror whose rim lies beyond the horizon: rays up to the horizon reach the
  // floor, those past it see the walls and the sky.
  MirrorSpec s = test::defaultMirror();
  s.rim_radius_m = 0.06;
  s.width = 1280;
  s.height = 1024;
  s.cx = 639.5;
  s.cy = 511.5;
  const OmniCamera cam(s);
  REQUIRE(cam.rimRadiusPx() > cam.horizonRadiusPx() + 5);
  CHECK(std::isinf(cam.floorRangeM()));
  const double h = cam.horizonRadiusPx();
  const auto below = cam.pixelToFloor(cam.center() + Eigen::Vector2d(h - 0.5, 0));
  REQUIRE(below);
  CHECK(below->norm() > 100.0);  // half a pixel inside the horizon is far away
  CHECK_FALSE(cam.pixelToFloor(cam.center() + Eigen::Vector2d(h + 0.5, 0)));
  const auto ray = cam.backProject(cam.center() + Eigen::Vector2d(h + 0.5, 0));
  REQUIRE(ray);
  CHECK(ray->direction.z() > 0.0);
  CHECK_FALSE(cam.floorDistanceIdeal(h));
  CHECK_FALSE(cam.floorDistanceIdeal(-1.0));
}

TEST_CASE("ground resolution: radial coarsens much faster than tangential") {
  const OmniCamera cam(test::defaultMirror());
  const auto r1 = cam.groundResolution(1.0);
  const auto r10 = cam.groundResolution(10.0);
  REQUIRE(r1);
  REQUIRE(r10);
  // Tangential: a circle of radius D maps onto one of radius rho, so D / rho per pixel.
  CHECK(r10->tangential_cm_per_px ==
        Approx(100.0 * 10.0 / cam.floorRadiusIdeal(10.0)).epsilon(1e-6));
  // Radial: the derivative of the radius formula.
  const double eps = 1e-5;
  const double drho =
      (cam.floorRadiusIdeal(1.0 + eps) - cam.floorRadiusIdeal(1.0 - eps)) / (2 * eps);
  CHECK(r1->radial_cm_per_px == Approx(100.0 / drho).epsilon(1e-6));
  CHECK(r10->radial_cm_per_px > 5.0 * r10->tangential_cm_per_px);
}
