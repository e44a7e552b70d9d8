#include "omnipitch/localizer/rectification.hpp"

#include <catch2/catch.hpp>

#include "omnipitch/localizer/hough_filter.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {
// Pieces of 20 cm along a floor line, as the image segments the camera would see.
LineSegments imageSegmentsOf(
    const OmniCamera& cam, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>* floor_pieces) {
  LineSegments out;
  const int n = static_cast<int>((to - from).norm() / 0.2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = from + (to - from) * i / n, b = from + (to - from) * (i + 1) / n;
    const auto pa = cam.floorToPixel(a), pb = cam.floorToPixel(b);
    REQUIRE(pa);
    REQUIRE(pb);
    out.segments.push_back({*pa, *pb, 0, i, i + 1});
    floor_pieces->emplace_back(a, b);
  }
  return out;
}
}  // namespace

TEST_CASE("rectification recovers floor segments through the calibration and the exact model") {
  const OmniCamera cam(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  const RadialCalibration calib = calibrateCamera(cam).calibration;
  // The calibration's own bar out to 6 m (mirror tests): its residual is the error here.
  constexpr double kCalibrationM = 0.01;
  constexpr double kExactM = 1e-6;  // closed-form model, only rounding error
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> truth;
  const LineSegments image = imageSegmentsOf(cam, {2.0, -3.0}, {2.0, 4.0}, &truth);
  for (const auto& [rectifier, tol] : {std::pair{Rectifier::fromCalibration(calib), kCalibrationM},
                                       std::pair{Rectifier::fromCamera(cam), kExactM}}) {
    const RectifiedSegments r = rectifySegments(image, rectifier);
    REQUIRE(r.segments.size() == truth.size());
    CHECK(r.dropped_unmapped == 0);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      CHECK((r.segments[i].a_m - truth[i].first).norm() <= tol);
      CHECK((r.segments[i].b_m - truth[i].second).norm() <= tol);
      CHECK(r.segments[i].image_segment == static_cast<int>(i));
    }
  }
}

TEST_CASE("segments beyond the calibrated radius are dropped and counted") {
  const OmniCamera cam(loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json")));
  const RadialCalibration calib = calibrateCamera(cam, 8, 6.0).calibration;  // fitted to 6 m only
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> truth;
  const LineSegments image = imageSegmentsOf(cam, {5.0, 0.0}, {9.0, 0.0}, &truth);
  const RectifiedSegments r = rectifySegments(image, Rectifier::fromCalibration(calib));
  CHECK(r.dropped_unmapped > 0);
  CHECK(r.segments.size() + static_cast<std::size_t>(r.dropped_unmapped) == truth.size());
}
