// End to end: rendered frames at poses spread over the whole field go through the whole
// localizer, and its poses are scored against the renderer's ground truth.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double k = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(k));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (k - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Errors {
  double position_m;
  double heading_deg;
};

// The estimate or its twin, whichever is nearer the truth: the localizer leaves the
// field's center symmetry open.
Errors foldedErrors(const PoseEstimate& e, const Pose2& truth) {
  Errors best{1e9, 1e9};
  for (const Pose2& p : {e.field_from_robot, e.twin}) {
    const double d = (p.t - truth.t).norm();
    if (d < best.position_m)
      best = {d, std::abs(wrapAngle(p.theta - truth.theta)) * 180.0 / M_PI};
  }
  return best;
}

}  // namespace

TEST_CASE("the localizer finds the pose on rendered frames all over the field") {
  // A right pose is within these of the truth; a wrong one (another circle, the wrong
  // principal orientation) is metres or degrees off.
  constexpr double kRightPoseM = 0.5;
  constexpr double kRightPoseDeg = 5.0;
  constexpr double kMinCircleVisible = 0.7;

  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer renderer(scene);
  const OmniCamera camera(scene.mirror);
  const RadialCalibration calibration = calibrateCamera(camera).calibration;
  const Localizer localizer(Rectifier::fromCalibration(calibration), scene.field,
                            searchMask(calibration, {scene.mirror.width, scene.mirror.height},
                                       camera.rimRadiusPx()));

  // One pose in each cell of a 12 x 10 grid over the field, at a random spot of the cell
  // and a random heading.
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int nx = 12, ny = 10;
  const double length = scene.field.length_m, width = scene.field.width_m;
  int frames = 0, right = 0;
  std::vector<double> position_m, heading_deg;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const Pose2 truth(length * ((ix + unit(rng)) / nx - 0.5), width * ((iy + unit(rng)) / ny - 0.5),
                        M_PI * (2.0 * unit(rng) - 1.0));
      const RenderedFrame frame = renderer.render(truth, frames);
      if (frame.circle_visible < kMinCircleVisible) continue;
      ++frames;
      const Localization r = localizer.localize(frame.image);
      if (!r.estimate.ok) {
        std::printf("  miss at (%.2f, %.2f, %.1f deg), circle %.0f %% visible: %s\n", truth.x(),
                    truth.y(), truth.theta * 180 / M_PI, 100 * frame.circle_visible,
                    r.estimate.reason.c_str());
        continue;
      }
      const Errors e = foldedErrors(r.estimate, truth);
      if (e.position_m > kRightPoseM || e.heading_deg > kRightPoseDeg) {
        std::printf("  wrong at (%.2f, %.2f, %.1f deg): off by %.2f m, %.1f deg\n", truth.x(),
                    truth.y(), truth.theta * 180 / M_PI, e.position_m, e.heading_deg);
        continue;
      }
      ++right;
      position_m.push_back(e.position_m);
      heading_deg.push_back(e.heading_deg);
    }
  }
  REQUIRE(frames >= 100);
  REQUIRE(!position_m.empty());
  const double success = static_cast<double>(right) / frames;
  const double pos_median = percentile(position_m, 0.5), head_median = percentile(heading_deg, 0.5);
  std::printf(
      "localizer on %d rendered frames (circle >= %.0f %% visible): right pose %d (%.1f %%); "
      "folded position error median %.3f m, p95 %.3f m; heading error median %.3f deg, p95 %.3f "
      "deg\n",
      frames, 100 * kMinCircleVisible, right, 100 * success, pos_median,
      percentile(position_m, 0.95), head_median, percentile(heading_deg, 0.95));
  CHECK(success >= 0.95);
  CHECK(pos_median <= 0.05);
  CHECK(head_median <= 1.0);
}
