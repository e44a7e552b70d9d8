#include "omnipitch/mirror/radial_calibration.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <Eigen/Geometry>

#include "mirror_test_util.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {
// The paper's degree-8 polynomial must rectify the near field (where the center circle
// and most lines are seen) to a centimetre: a twelfth of a line's width.
constexpr double kNearResidualM = 0.01;
constexpr double kNearRangeM = 6.0;
// Out to 10 m the radial pixel footprint is ~19 cm; 2.5 cm keeps a rectified far line
// within a fifth of its 12.5 cm width.
constexpr double kFarResidualM = 0.025;
constexpr double kFarRangeM = 10.0;

// Largest |calibrated - true| floor distance on a dense grid of distances, independent
// of the samples the fit used.
double maxError(const OmniCamera& cam, const RadialCalibration& calib, double to_m) {
  double worst = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const double d = to_m * i / 2000;
    const std::optional<double> fitted = calib.distance(cam.floorRadiusIdeal(d));
    REQUIRE(fitted);
    worst = std::max(worst, std::abs(*fitted - d));
  }
  return worst;
}
}  // namespace

TEST_CASE("degree-8 calibration of the default mirror rectifies to a centimetre") {
  const OmniCamera cam(test::defaultMirror());
  const CalibrationFit fit = calibrateCamera(cam, 8, kFarRangeM);
  const double near = maxError(cam, fit.calibration, kNearRangeM);
  const double far = maxError(cam, fit.calibration, kFarRangeM);
  std::printf("degree 8: max error %.2f cm out to %.0f m, %.2f cm out to %.0f m, rms %.2f cm\n",
              100 * near, kNearRangeM, 100 * far, kFarRangeM, 100 * fit.rms_m);
  CHECK(near <= kNearResidualM);
  CHECK(far <= kFarResidualM);
  // The fit's own residuals tell the same story.
  CHECK(*fit.maxAbsResidual(0, kNearRangeM) <= kNearResidualM);
}

TEST_CASE("lower polynomial degrees rectify worse") {
  const OmniCamera cam(test::defaultMirror());
  double previous = INFINITY;
  for (const int degree : {2, 4, 6, 8, 10}) {
    const double err =
        maxError(cam, calibrateCamera(cam, degree, kFarRangeM).calibration, kFarRangeM);
    std::printf("degree %2d: max error %.2f cm out to %.0f m\n", degree, 100 * err, kFarRangeM);
    CHECK(err < previous);
    previous = err;
  }
}

TEST_CASE("the calibration maps pixels in the camera's own azimuth") {
  const OmniCamera cam(test::defaultMirror());
  const RadialCalibration calib = calibrateCamera(cam).calibration;
  for (const Eigen::Vector2d& px : test::ringPixels(cam)) {
    const auto exact = cam.pixelToFloor(px);
    const auto fitted = calib.pixelToFloor(px);
    if (!fitted) continue;  // beyond the fitted radius
    REQUIRE(exact);
    if (exact->norm() < 1e-6) continue;
    CHECK(exact->normalized().dot(fitted->normalized()) > 1 - 1e-12);
  }
  // floorToPixel inverts pixelToFloor.
  for (const Eigen::Vector2d& px : test::ringPixels(cam)) {
    const auto floor = calib.pixelToFloor(px);
    if (!floor || floor->norm() < 0.05) continue;  // D(rho) is flat only at the very center
    const auto back = calib.floorToPixel(*floor);
    REQUIRE(back);
    CHECK((*back - px).norm() < 1e-6);
  }
  CHECK_FALSE(calib.floorToPixel({50.0, 0.0}));
  CHECK_FALSE(calib.distance(calib.maxRadiusPx() + 1.0));
  CHECK_FALSE(calib.distance(-1.0));
}

TEST_CASE("calibration save/load round trip") {
  const OmniCamera cam(test::defaultMirror());
  const RadialCalibration calib = calibrateCamera(cam).calibration;
  const std::string path = (test::scratchDir("calibration") / "calib.json").string();
  calib.save(path);
  const RadialCalibration back = RadialCalibration::load(path);
  CHECK(back.degree() == calib.degree());
  CHECK((back.center() - calib.center()).norm() == 0.0);
  for (double rho = 0; rho <= calib.maxRadiusPx(); rho += 7.3) {
    CHECK(*back.distance(rho) == Approx(*calib.distance(rho)).epsilon(1e-15).margin(1e-15));
  }
}

// What the calibration was made for: its frames' size, kept in the file; a frame of another
// size is refused, and without a size a frame must at least hold the center.
TEST_CASE("a calibration knows the size of its frames and refuses others") {
  RadialCalibration calib = calibrateCamera(OmniCamera(test::defaultMirror())).calibration;
  CHECK_FALSE(calib.imageSize());
  CHECK_NOTHROW(calib.checkFrame("f.png", 1024, 768));
  CHECK_THROWS_WITH(calib.checkFrame("f.png", 1, 1, "c.json"),
                    Contains("f.png: the frame is 1x1 px and does not hold the center of c.json"));
  calib.setImageSize(Eigen::Vector2i(1024, 768));
  const std::string path = (test::scratchDir("calibration_size") / "sized.json").string();
  calib.save(path);
  const RadialCalibration back = RadialCalibration::load(path);
  REQUIRE(back.imageSize());
  CHECK(*back.imageSize() == Eigen::Vector2i(1024, 768));
  CHECK(back == calib);
  CHECK_NOTHROW(back.checkFrame("f.png", 1024, 768));
  for (const auto& [w, h] :
       std::vector<std::pair<int, int>>{{1024, 767}, {2048, 1536}, {768, 1024}}) {
    CHECK_THROWS_WITH(back.checkFrame("f.png", w, h, "c.json"),
                      Contains("f.png: the frame is " + std::to_string(w) + "x" +
                               std::to_string(h) + " px, c.json is for 1024x768 px frames"));
  }
  // A size that cannot hold the center, or none at all.
  CHECK_THROWS_WITH(calib.setImageSize(Eigen::Vector2i(400, 300)), Contains("lies outside it"));
  CHECK_THROWS_WITH(calib.setImageSize(Eigen::Vector2i(0, 768)), Contains("1 .. 16384"));
  nlohmann::json j = back.toJson();
  for (const nlohmann::json& bad : {nlohmann::json{1024}, nlohmann::json{1024.5, 768},
                                    nlohmann::json{1024, -1}, nlohmann::json{400, 300}}) {
    j["image_size_px"] = bad;
    CHECK_THROWS_WITH(RadialCalibration::fromJson(j, "c.json"),
                      Contains("c.json") && Contains("image_size_px"));
  }
}

TEST_CASE("bad calibration input is an error that says what is wrong") {
  std::vector<RadialSample> few{{0, 0}, {10, 0.1}, {20, 0.2}, {30, 0.35}, {40, 0.5}};
  REQUIRE_THROWS_WITH(fitRadialCalibration(few, 8, {0, 0}),
                      Contains("degree 8") && Contains(">= 9 distinct radii") && Contains("got 5"));
  REQUIRE_THROWS_WITH(fitRadialCalibration(few, 0, {0, 0}), Contains("degree"));
  REQUIRE_NOTHROW(fitRadialCalibration(few, 4, {0, 0}));

  nlohmann::json j = calibrateCamera(OmniCamera(test::defaultMirror())).calibration.toJson();
  j["coefficients_m"].erase(0);
  REQUIRE_THROWS_WITH(
      RadialCalibration::fromJson(j, "c.json"),
      Contains("c.json") && Contains("coefficients_m") && Contains("expected degree + 1"));
  REQUIRE_THROWS_AS(
      RadialCalibration::fromJson(nlohmann::json::parse(R"({"type": "ocam"})"), "c.json"),
      SpecError);
}

TEST_CASE("sampling beyond the floor range is refused") {
  const OmniCamera cam(test::defaultMirror());
  REQUIRE_THROWS_WITH(sampleRadialProfile(cam, 1e3, 100, 1),
                      Contains("seen all around only out to"));
}

TEST_CASE("the calibration error against the true mirror is the floor distance it misplaces") {
  const OmniCamera cam(test::defaultMirror());
  const RadialCalibration calib = calibrateCamera(cam).calibration;
  // An independent bound: the radial error on a dense grid of distances (maxError) is the
  // floor error of an ideal mounting, where the azimuth is exact.
  const double error = calibrationFloorErrorM(cam, calib, kFarRangeM);
  CHECK(error <= maxError(cam, calib, kFarRangeM) + 1e-6);
  CHECK(error > 0.0);
  CHECK(error < kFarResidualM);
  // A calibration 2 % long misplaces a floor point 10 m away by 20 cm.
  std::vector<double> longer = calib.coefficients();
  for (double& c : longer) c *= 1.02;
  const RadialCalibration wrong(calib.center(), calib.maxRadiusPx(), longer);
  CHECK(calibrationFloorErrorM(cam, wrong, kFarRangeM) == Approx(0.02 * kFarRangeM).epsilon(0.15));
}

TEST_CASE("a calibration's mask travels with it: relative to the file, wherever it is saved") {
  const std::filesystem::path dir = test::scratchDir("calibration_mask");
  RadialCalibration calib = calibrateCamera(OmniCamera(test::defaultMirror()), 4).calibration;
  calib.setMaskPath((dir / "masks" / "robot.png").string());
  calib.save((dir / "a.json").string());
  CHECK(readJsonFile((dir / "a.json").string())["mask"] == "masks/robot.png");
  const RadialCalibration back = RadialCalibration::load((dir / "a.json").string());
  CHECK(std::filesystem::path(back.maskPath()) == (dir / "masks" / "robot.png").lexically_normal());
  // Saved elsewhere, the path is rewritten to reach the same file.
  std::filesystem::create_directories(dir / "elsewhere");
  back.save((dir / "elsewhere" / "b.json").string());
  CHECK(readJsonFile((dir / "elsewhere" / "b.json").string())["mask"] == "../masks/robot.png");
  nlohmann::json j = calib.toJson();
  j["mask"] = 3;
  CHECK_THROWS_WITH(RadialCalibration::fromJson(j, "c.json"),
                    Contains("c.json") && Contains("mask"));
}

TEST_CASE("a calibration holds only over its radii: a smallest radius, a truncated reach") {
  const RadialCalibration full = calibrateCamera(OmniCamera(test::defaultMirror()), 8).calibration;
  RadialCalibration inner = full;
  inner.setMinRadiusPx(100.0);
  CHECK_FALSE(inner.distance(99.0));
  CHECK_FALSE(inner.pixelToFloor(inner.center() + Eigen::Vector2d(60.0, 0.0)));
  CHECK(*inner.distance(150.0) == *full.distance(150.0));
  // floorToPixel finds nothing nearer than the smallest radius sees.
  CHECK_FALSE(inner.floorToPixel({0.9 * *full.distance(100.0), 0.0}));
  const Eigen::Vector2d px = *inner.floorToPixel({0.0, *full.distance(180.0)});
  CHECK((px - inner.center()).norm() == Approx(180.0).margin(1e-6));
  // The range survives a save and a load.
  const std::string path = (test::scratchDir("calibration_range") / "c.json").string();
  inner.save(path);
  CHECK(RadialCalibration::load(path).minRadiusPx() == 100.0);
  CHECK_THROWS_WITH(inner.setMinRadiusPx(inner.maxRadiusPx()), Contains("min_radius_px"));

  // Truncated: the same distances, held to the new reach only.
  const RadialCalibration short_reach = inner.truncated(200.0);
  for (double r = 100.0; r <= 200.0; r += 3.7)
    CHECK(*short_reach.distance(r) == Approx(*full.distance(r)).epsilon(1e-12));
  CHECK_FALSE(short_reach.distance(201.0));
  CHECK(short_reach.minRadiusPx() == 100.0);
  CHECK_FALSE(full.firstFallPx());  // the model's profile grows all the way
  // A profile that turns: D = 4 x (1 - x) on [0, 1] stops growing at x = 1/2.
  const RadialCalibration turning({0, 0}, 100.0, {0.0, 4.0, -4.0});
  REQUIRE(turning.firstFallPx(0.25));
  CHECK(*turning.firstFallPx(0.25) == Approx(50.0).margin(0.3));
}

TEST_CASE("a calibration's view tilt: the two maps invert each other and the file keeps it") {
  const OmniCamera camera(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  RadialCalibration c = calibrateCamera(camera).calibration;
  const Eigen::Vector2d floor(3.0, -1.5);
  const Eigen::Vector2d untilted_pixel = *c.floorToPixel(floor);
  c.setTilt(ViewTilt{0.75, 0.01, -0.02});
  const std::optional<Eigen::Vector2d> pixel = c.floorToPixel(floor);
  REQUIRE(pixel);
  CHECK((*pixel - untilted_pixel).norm() > 1.0);  // the tilt moves where the floor is seen
  CHECK((*c.pixelToFloor(*pixel) - floor).norm() < 1e-6);
  // A ray turned by the tilt, by hand: the floor point of the untilted ray (D u, -h) turned
  // about y by -0.02 and about x by 0.01.
  const Eigen::Vector2d v =
      *c.distance((*pixel - c.center()).norm()) * (*pixel - c.center()).normalized();
  const Eigen::Vector3d w =
      Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()) *
      (Eigen::AngleAxisd(-0.02, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(v.x(), v.y(), -0.75));
  CHECK((Eigen::Vector2d(-0.75 * w.x() / w.z(), -0.75 * w.y() / w.z()) - floor).norm() < 1e-6);

  const auto dir = test::scratchDir("calib_tilt");
  c.save((dir / "c.json").string());
  const RadialCalibration back = RadialCalibration::load((dir / "c.json").string());
  REQUIRE(back.tilt());
  CHECK(std::abs(back.tilt()->about_y_rad + 0.02) < 1e-12);
  CHECK((*back.floorToPixel(floor) - *pixel).norm() < 1e-9);

  nlohmann::json j = c.toJson();
  j["tilt"]["viewpoint_height_m"] = -1;
  CHECK_THROWS_WITH(RadialCalibration::fromJson(j, "c.json"),
                    Contains("c.json") && Contains("tilt") && Contains("viewpoint_height_m"));
}

TEST_CASE("radiusAt inverts the radial profile within its range") {
  const RadialCalibration calib = calibrateCamera(OmniCamera(test::defaultMirror())).calibration;
  for (const double d : {0.3, 0.7, 2.0, 6.0, 9.5}) {
    const std::optional<double> rho = calib.radiusAt(d);
    REQUIRE(rho);
    CHECK(*calib.distance(*rho) == Approx(d).margin(1e-9));
  }
  CHECK_FALSE(calib.radiusAt(-1.0));
  CHECK_FALSE(calib.radiusAt(*calib.distance(calib.maxRadiusPx()) + 0.1));
}

TEST_CASE("floorPerPixelM is the floor a pixel spans: D's difference across a pixel") {
  const RadialCalibration calib = calibrateCamera(OmniCamera(test::defaultMirror())).calibration;
  for (const double d : {0.7, 2.0, 4.0, 8.0}) {
    const double rho = *calib.radiusAt(d);
    const double across = *calib.distance(rho + 0.5) - *calib.distance(rho - 0.5);
    CHECK(*calib.floorPerPixelM(d) == Approx(across).epsilon(1e-3));
  }
  // The mirror-shape study's figures for the hyperbolic mirror: 4.6 cm at 4 m, 13.3 at 8 m.
  CHECK(*calib.floorPerPixelM(8.0) == Approx(0.133).margin(0.01));
  CHECK_FALSE(calib.floorPerPixelM(*calib.distance(calib.maxRadiusPx()) + 0.1));
}

TEST_CASE("radiusAt finds the radius that a plain bisection finds, to 1e-9 px") {
  const RadialCalibration calib = calibrateCamera(OmniCamera(test::defaultMirror())).calibration;
  const double d_min = *calib.distance(calib.minRadiusPx());
  const double d_max = *calib.distance(calib.maxRadiusPx());
  for (int i = 0; i <= 200; ++i) {
    // Both ends of the range included.
    const double d = d_min + (d_max - d_min) * i / 200.0;
    double lo = calib.minRadiusPx(), hi = calib.maxRadiusPx();
    while (hi - lo > 1e-11) {
      const double mid = 0.5 * (lo + hi);
      (*calib.distance(mid) < d ? lo : hi) = mid;
    }
    const std::optional<double> rho = calib.radiusAt(d);
    INFO("distance " << d << " m");
    REQUIRE(rho);
    CHECK(std::abs(*rho - 0.5 * (lo + hi)) < 1e-9);
  }
}

TEST_CASE("a calibration's floor sd: interpolated between its distances, kept by the file") {
  RadialCalibration c({320, 240}, 200, {0.0, 2.0, 1.0});
  CHECK(c.floorSd().empty());
  CHECK(floorSdAt(c.floorSd(), 3.0) == 0.0);  // not said: taken as exact
  c.setFloorSd({{1.0, 0.01}, {3.0, 0.03}, {5.0, 0.07}});
  CHECK(floorSdAt(c.floorSd(), 0.5) == Approx(0.01));  // the nearest one's beyond them
  CHECK(floorSdAt(c.floorSd(), 2.0) == Approx(0.02));
  CHECK(floorSdAt(c.floorSd(), 4.5) == Approx(0.06));
  CHECK(floorSdAt(c.floorSd(), 9.0) == Approx(0.07));
  const auto dir = test::scratchDir("calib_floor_sd");
  c.save((dir / "c.json").string());
  CHECK(RadialCalibration::load((dir / "c.json").string()) == c);
  CHECK(c.truncated(150).floorSd() == c.floorSd());

  CHECK_THROWS_AS(c.setFloorSd({{2.0, 0.01}, {1.0, 0.01}}), InputError);  // not ascending
  CHECK_THROWS_AS(c.setFloorSd({{1.0, -0.01}}), InputError);
  nlohmann::json j = c.toJson();
  j["floor_sd"]["sd_m"] = {0.01, 0.02};
  CHECK_THROWS_WITH(RadialCalibration::fromJson(j, "c.json"),
                    Contains("c.json") && Contains("floor_sd") && Contains("one per distance"));
  j["floor_sd"]["sd_m"] = {0.01, 0.02, 1e9};
  CHECK_THROWS_WITH(RadialCalibration::fromJson(j, "c.json"),
                    Contains("c.json") && Contains("floor_sd") && Contains("0 .. 10 m"));
}
