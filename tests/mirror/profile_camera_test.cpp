// Cameras that are data (camera_model.hpp): mirrors of revolution by exact reflection
// (ProfileCamera), checked against the closed form of the hyperbolic mirror, against ray
// traces of the sphere and the cone written here from their geometry alone, and against
// the laws the equiangular, parabolic and constant-resolution mirrors are defined by; and
// a calibration as a camera (CalibrationCamera).

#include <catch2/catch.hpp>

#include <cmath>

#include "mirror_test_util.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/mirror/calibration_camera.hpp"
#include "omnipitch/mirror/camera_spec.hpp"
#include "omnipitch/mirror/profile_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

using namespace omnipitch;

namespace {

// The default hyperbolic mirror described as a profile: vertex c - a below the viewpoint,
// the pinhole at the outer focus a + c below the vertex.
ProfileCameraSpec hyperbolicProfile(const MirrorSpec& m) {
  const double c = std::hypot(m.a_m, m.b_m);
  ProfileCameraSpec s;
  s.profile.shape = "hyperbolic";
  s.profile.a_m = m.a_m;
  s.profile.b_m = m.b_m;
  s.rim_radius_m = m.rim_radius_m;
  s.vertex_height_m = m.viewpoint_height_m - (c - m.a_m);
  s.vertex_distance_m = m.a_m + c;
  s.focal_px = m.focal_px;
  s.cx = m.cx;
  s.cy = m.cy;
  s.width = m.width;
  s.height = m.height;
  return s;
}

// A 1024 x 768 perspective camera 0.75 m up, 4 cm under the vertex of a 4 cm rim.
ProfileCameraSpec perspective(const std::string& shape) {
  ProfileCameraSpec s;
  s.profile.shape = shape;
  s.rim_radius_m = 0.04;
  s.vertex_height_m = 0.75;
  s.vertex_distance_m = 0.04;
  s.focal_px = 400;
  s.cx = 511.5;
  s.cy = 383.5;
  s.width = 1024;
  s.height = 768;
  return s;
}

Eigen::Vector2d reflected(const Eigen::Vector2d& u, const Eigen::Vector2d& normal) {
  const Eigen::Vector2d n = normal.normalized();
  return u - 2.0 * u.dot(n) * n;
}

}  // namespace

TEST_CASE("a hyperbolic profile under a pinhole at its focus is the closed form to 1e-6 px") {
  const MirrorSpec m = test::defaultMirror();
  const OmniCamera closed(m);
  const ProfileCamera traced(hyperbolicProfile(m));
  CHECK(std::abs(traced.rimRadiusPx() - closed.rimRadiusPx()) < 1e-9);
  CHECK((traced.viewpoint() - closed.viewpoint()).norm() < 1e-9);
  CHECK(traced.viewpointSpreadM() < 1e-9);
  double worst = 0;
  int compared = 0;
  for (double d = 0.3; d <= 12.0; d += 0.3) {
    for (int k = 0; k < 12; ++k) {
      const Eigen::Vector2d p = d * Eigen::Vector2d(std::cos(k * 0.53), std::sin(k * 0.53));
      const std::optional<Eigen::Vector2d> a = closed.floorToPixel(p), b = traced.floorToPixel(p);
      REQUIRE(a.has_value() == b.has_value());
      if (!a) continue;
      worst = std::max(worst, (*a - *b).norm());
      ++compared;
    }
  }
  INFO("worst " << worst << " px over " << compared << " floor points");
  CHECK(compared > 400);
  CHECK(worst < 1e-6);
  // And the rays themselves, out to the rim.
  for (const Eigen::Vector2d& px : test::ringPixels(closed)) {
    const std::optional<Ray> a = closed.backProject(px), b = traced.backProject(px);
    REQUIRE(a.has_value() == b.has_value());
    if (!a) continue;
    CHECK((a->direction - b->direction).norm() < 1e-9);
  }
}

TEST_CASE("a spherical mirror agrees with a ray-sphere intersection") {
  ProfileCameraSpec s = perspective("spherical");
  s.profile.radius_m = 0.05;
  const ProfileCamera camera(s);
  // The sphere's center on the axis, R above the vertex (camera frame: pinhole at 0).
  const double R = 0.05, pinhole_z = s.vertex_height_m - s.vertex_distance_m;
  const Eigen::Vector3d center(0, 0, s.vertex_distance_m + R);
  int checked = 0;
  for (double rho = 0.0; rho <= camera.rimRadiusPx(); rho += 7.3) {
    const Eigen::Vector3d d = Eigen::Vector3d(rho / s.focal_px, 0, 1).normalized();
    // |t d - center|^2 = R^2, the nearer root.
    const double b = d.dot(center), disc = b * b - (center.squaredNorm() - R * R);
    REQUIRE(disc >= 0);
    const double t = b - std::sqrt(disc);
    const Eigen::Vector3d hit = t * d, n = (hit - center) / R;
    const Eigen::Vector3d out = d - 2 * d.dot(n) * n;
    const std::optional<Ray> ray = camera.backProject(camera.center() + Eigen::Vector2d(rho, 0));
    REQUIRE(ray);
    CHECK((ray->origin - (hit + Eigen::Vector3d(0, 0, pinhole_z))).norm() < 1e-12);
    CHECK((ray->direction - out).norm() < 1e-12);
    ++checked;
  }
  CHECK(checked > 30);
  // Not central: the rays miss any single point by millimetres.
  CHECK(camera.viewpointSpreadM() > 1e-3);
}

TEST_CASE("a conical mirror agrees with a ray-cone intersection") {
  ProfileCameraSpec s = perspective("conical");
  s.profile.half_angle_rad = 50.0 * M_PI / 180;
  const ProfileCamera camera(s);
  const double cot = 1.0 / std::tan(s.profile.half_angle_rad);
  for (double rho = 5.0; rho <= camera.rimRadiusPx(); rho += 9.1) {
    // In the ray's vertical plane: r = T z meets z = d + r cot(beta).
    const double T = rho / s.focal_px, z = s.vertex_distance_m / (1 - T * cot), r = T * z;
    const Eigen::Vector2d out = reflected(Eigen::Vector2d(T, 1).normalized(), {-cot, 1});
    const std::optional<Ray> ray = camera.backProject(camera.center() + Eigen::Vector2d(0, rho));
    REQUIRE(ray);  // along +v: the robot's +y
    CHECK(std::abs(ray->origin.y() - r) < 1e-12);
    CHECK(std::abs(ray->origin.x()) < 1e-15);
    CHECK(std::abs(ray->origin.z() - (s.vertex_height_m - s.vertex_distance_m + z)) < 1e-12);
    CHECK(std::abs(ray->direction.y() - out.x()) < 1e-12);
    CHECK(std::abs(ray->direction.z() - out.y()) < 1e-12);
  }
}

TEST_CASE("an equiangular mirror turns each ray by gain times its angle") {
  ProfileCameraSpec s = perspective("equiangular");
  s.profile.gain = 5;
  s.rim_radius_m = 0.03;
  const ProfileCamera camera(s);
  int checked = 0;
  for (double rho = 0.5; rho < camera.rimRadiusPx(); rho += 3.7) {
    const std::optional<ProfileCamera::Trace> t = camera.trace(rho);
    REQUIRE(t);
    // The ray leaves the pinhole at atan(rho / f) from the axis and the mirror at
    // gain times that from the downward vertical.
    const double in = std::atan(rho / s.focal_px), out = std::atan2(t->dir_r, -t->dir_z);
    CHECK(std::abs(out - s.profile.gain * in) < 1e-9);
    ++checked;
  }
  CHECK(checked > 20);
}

TEST_CASE("a parabolic mirror under an orthographic camera has one viewpoint, at its focus") {
  ProfileCameraSpec s = perspective("parabolic");
  s.orthographic = true;
  s.profile.p_m = 0.02;
  s.px_per_m = 9000;
  const ProfileCamera camera(s);
  CHECK(std::abs(camera.viewpoint().z() - (s.vertex_height_m + s.profile.p_m / 2)) < 1e-12);
  CHECK(camera.viewpointSpreadM() < 1e-12);
  CHECK(std::abs(camera.rimRadiusPx() - 360.0) < 1e-9);
}

TEST_CASE("a constant-resolution mirror sees the floor at metres_per_px times the radius") {
  ProfileCameraSpec s = perspective("constant_resolution");
  s.profile.metres_per_px = 0.02;
  s.rim_radius_m = 0.03;
  const ProfileCamera camera(s);
  int checked = 0;
  for (double rho = 1.0; rho < camera.rimRadiusPx(); rho += 4.1) {
    const std::optional<Eigen::Vector2d> p =
        camera.pixelToFloor(camera.center() + rho * Eigen::Vector2d(0.6, 0.8));
    REQUIRE(p);
    CHECK(std::abs(p->norm() - 0.02 * rho) < 1e-6);  // a micrometre at up to 5 m
    ++checked;
  }
  CHECK(checked > 20);
}

TEST_CASE("a profile table follows the shape it was sampled from") {
  ProfileCameraSpec sphere = perspective("spherical");
  sphere.profile.radius_m = 0.05;
  ProfileCameraSpec table = perspective("table");
  for (int i = 0; i <= 100; ++i) {
    const double r = 0.0405 * i / 100;
    table.profile.rows.emplace_back(r, 0.05 - std::sqrt(0.05 * 0.05 - r * r));
  }
  const ProfileCamera a(sphere), b(table);
  for (double d = 0.5; d <= 4.0; d += 0.5) {
    const std::optional<Eigen::Vector2d> pa = a.floorToPixel({d, 0}), pb = b.floorToPixel({d, 0});
    REQUIRE(pa);
    REQUIRE(pb);
    INFO("at " << d << " m");
    CHECK((*pa - *pb).norm() < 0.05);  // rows 0.4 mm apart: a twentieth of a pixel
  }
}

TEST_CASE("profile camera specs: JSON round trip and clear errors") {
  ProfileCameraSpec s = perspective("equiangular");
  s.profile.gain = 4;
  s.name = "eq";
  const nlohmann::json j = toJson(s);
  const ProfileCameraSpec back = profileCameraSpecFromJson(j, "test.json");
  CHECK(toJson(back) == j);

  nlohmann::json bad = j;
  bad["profile"]["shape"] = "elliptic";
  CHECK_THROWS_WITH(profileCameraSpecFromJson(bad, "cam.json"),
                    Catch::Contains("cam.json") && Catch::Contains("profile.shape"));
  bad = j;
  bad["profile"]["gian"] = 3;
  CHECK_THROWS_WITH(profileCameraSpecFromJson(bad, "cam.json"), Catch::Contains("gian"));
  ProfileCameraSpec sphere = perspective("spherical");
  sphere.profile.radius_m = 0.03;  // smaller than the rim
  CHECK_THROWS_WITH(ProfileCamera(sphere), Catch::Contains("profile.radius_m"));
  ProfileCameraSpec table = perspective("table");
  table.profile.rows = {{0.001, 0}, {0.02, 0.001}, {0.05, 0.01}};
  CHECK_THROWS_WITH(ProfileCamera(table), Catch::Contains("[0, 0]"));
}

TEST_CASE("camera files: the kind picks the model, errors name the file") {
  const MirrorSpec m = test::defaultMirror();
  nlohmann::json hyper = toJson(m);
  hyper["kind"] = "hyperbolic";
  CHECK(cameraFromJson(hyper, "h.json", ".")->kind() == "hyperbolic");
  nlohmann::json profile = toJson(hyperbolicProfile(m));
  profile["kind"] = "profile";
  CHECK(cameraFromJson(profile, "p.json", ".")->kind() == "profile");
  nlohmann::json none = profile;
  none["kind"] = "fisheye";
  CHECK_THROWS_WITH(cameraFromJson(none, "p.json", "."),
                    Catch::Contains("p.json") && Catch::Contains("kind"));
  const nlohmann::json calib = {{"kind", "calibration"},
                                {"calibration", "scenes/real/cnc-lab-2015/calib-carpet.json"},
                                {"viewpoint_height_m", 0.6},
                                {"width", 640},
                                {"height", 480}};
  const auto camera = cameraFromJson(calib, "c.json", test::sourcePath("."));
  CHECK(camera->kind() == "calibration");
  nlohmann::json no_height = calib;
  no_height.erase("viewpoint_height_m");
  CHECK_THROWS_WITH(cameraFromJson(no_height, "c.json", test::sourcePath(".")),
                    Catch::Contains("c.json") && Catch::Contains("viewpoint_height_m"));
}

TEST_CASE("a calibration camera sees each floor point where the calibration puts it") {
  const CalibrationFit fit = calibrateCamera(OmniCamera(test::defaultMirror()));
  const CalibrationCamera camera(fit.calibration, 0.75, 1024, 768);
  for (double d = 0.5; d <= 9.5; d += 0.5) {
    const Eigen::Vector2d p = d * Eigen::Vector2d(std::cos(d), std::sin(d));
    const std::optional<Eigen::Vector2d> px = camera.floorToPixel(p);
    REQUIRE(px);
    const std::optional<Ray> ray = camera.backProject(*px);
    REQUIRE(ray);
    CHECK((ray->origin - Eigen::Vector3d(0, 0, 0.75)).norm() < 1e-15);
    const std::optional<Eigen::Vector2d> back = camera.pixelToFloor(*px);
    REQUIRE(back);
    CHECK((*back - p).norm() < 1e-6);
  }
  // Outside the calibration's radii: nothing.
  CHECK_FALSE(
      camera.backProject(camera.center() + Eigen::Vector2d(fit.calibration.maxRadiusPx() + 2, 0)));
  CHECK_THROWS_WITH(CalibrationCamera(fit.calibration, 0.0, 1024, 768), Catch::Contains("height"));
  CHECK_THROWS_WITH(CalibrationCamera(fit.calibration, 0.75, 100, 100), Catch::Contains("center"));
}

// The paper's degree-8 polynomial in the image radius follows an equiangular mirror's
// floor (D = H tan(gain atan(rho / f)), steep towards the horizon) to 4 mm out to 3 m and
// 1.6 cm out to 4 m; 3.9 cm at 5 m, 20 cm at 8 m: a limit of the polynomial, not of the
// camera model.
TEST_CASE("the paper's polynomial fits an equiangular mirror near the robot") {
  ProfileCameraSpec s = perspective("equiangular");
  s.profile.gain = 5;
  s.rim_radius_m = 0.03;
  const ProfileCamera camera(s);
  CHECK(calibrationFloorErrorM(camera, calibrateCamera(camera, 8, 3.0).calibration, 3.0) < 0.005);
  CHECK(calibrationFloorErrorM(camera, calibrateCamera(camera, 8, 4.0).calibration, 4.0) < 0.02);
}
