#include "omnipitch/calib/center_fit.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {
// The paper's degree-8 polynomial must rectify the near field to a centimetre.
constexpr double kNearResidualM = 0.01;
constexpr double kNearRangeM = 6.0;

MirrorSpec defaultMirror() {
  return loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json"));
}
}  // namespace

TEST_CASE("the center fitted with the polynomial is where the mirror's axis meets the image") {
  // The principal point 4 px right of and 3 px above the image's nominal center: the
  // floor's rings are concentric about the true principal point.
  MirrorSpec spec = defaultMirror();
  const Eigen::Vector2d offset(4.0, -3.0);
  spec.mounting.principal_offset_px = offset;
  const OmniCamera cam(spec);
  const Eigen::Vector2d axis = cam.center() + offset;
  std::vector<PixelSample> samples;
  for (double rho = 2.0; rho < cam.rimRadiusPx(); rho += 2.0) {
    for (int k = 0; k < 64; ++k) {
      const double phi = 2.0 * M_PI * k / 64;
      const Eigen::Vector2d pixel = axis + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      const std::optional<Eigen::Vector2d> floor = cam.pixelToFloor(pixel);
      if (floor && floor->norm() < kNearRangeM) samples.push_back({pixel, floor->norm()});
    }
  }
  // One sample in twenty misread by half a metre: the robust weights ignore them.
  for (std::size_t i = 0; i < samples.size(); i += 20) samples[i].distance_m += 0.5;
  const CenterFit center_fit = fitRadialCalibrationAndCenter(samples, 8, cam.center());
  CHECK(center_fit.converged);
  CHECK(center_fit.iterations < 30);
  // The misread samples are the ones dropped (and few others).
  CHECK(center_fit.dropped >= samples.size() / 20);
  CHECK(center_fit.dropped <= samples.size() / 10);
  CHECK((center_fit.shift_px - offset).norm() < 0.05);
  const CalibrationFit& fitted = center_fit.fit;
  CHECK((fitted.calibration.center() - axis).norm() < 0.05);
  double worst_fitted = 0.0, worst_nominal = 0.0;
  const CalibrationFit nominal =
      fitRadialCalibration(radialSamples(samples, cam.center()), 8, cam.center());
  for (std::size_t i = 1; i < samples.size(); i += 20) {  // the samples read right
    const double truth = samples[i].distance_m;
    worst_fitted =
        std::max(worst_fitted,
                 std::abs(fitted.calibration.pixelToFloor(samples[i].pixel_px)->norm() - truth));
    worst_nominal =
        std::max(worst_nominal,
                 std::abs(nominal.calibration.pixelToFloor(samples[i].pixel_px)->norm() - truth));
  }
  CHECK(worst_fitted < kNearResidualM);
  CHECK(worst_nominal > 5 * kNearResidualM);  // the offset matters: fitting it is the fix

  // A center beyond the allowed shift is refused, not followed: these rings lie 20 px away.
  std::vector<PixelSample> far;
  for (const PixelSample& x : samples)
    far.push_back({x.pixel_px + Eigen::Vector2d(20, 0), x.distance_m});
  CHECK_THROWS_WITH(fitRadialCalibrationAndCenter(far, 8, cam.center(), 10.0),
                    Contains("do not fix a center"));
}
