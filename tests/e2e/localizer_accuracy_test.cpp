// End to end: rendered frames at poses spread over the whole field go through the whole
// localizer, and its poses are scored against the renderer's ground truth.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "accuracy_gates.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

// [long]: the sanitizers see the same code in "a fully hidden circle is no crash..." and
// in the localizer's own tests.
TEST_CASE("the localizer finds the pose on rendered frames all over the field", "[long]") {
  constexpr double kMinCircleVisible = 0.7;
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer renderer(scene);
  const Localizer localizer = sceneLocalizer(scene, sceneCalibration(scene));

  // One pose in each cell of a 12 x 10 grid over the field, at a random spot of the cell
  // and a random heading.
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int nx = 12, ny = 10;
  const double length = scene.field.length_m, width = scene.field.width_m;
  const SuccessThresholds right;
  std::vector<FrameScore> scores;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const Pose2 truth(length * ((ix + unit(rng)) / nx - 0.5),
                        width * ((iy + unit(rng)) / ny - 0.5), M_PI * (2.0 * unit(rng) - 1.0));
      const RenderedFrame frame = renderer.render(truth, static_cast<int>(scores.size()));
      if (frame.circle_visible < kMinCircleVisible) continue;
      const Localization r = localizer.localize(frame.image);
      scores.push_back(scoreFrame(
          truth, r.estimate.ok ? std::optional<Pose2>(r.estimate.field_from_robot) : std::nullopt));
      if (!isSuccess(scores.back(), right)) {
        std::printf("  no success at (%.2f, %.2f, %.1f deg), circle %.0f %% visible: %s\n",
                    truth.x(), truth.y(), truth.theta * 180 / M_PI, 100 * frame.circle_visible,
                    r.estimate.ok ? "wrong pose" : poseFailureText(r.estimate.failure));
      }
    }
  }
  const ScoreSummary s = summarize(scores, right);
  std::printf(
      "localizer on %d rendered frames (circle >= %.0f %% visible): success %.1f %%; folded "
      "position error median %.3f m, p95 %.3f m; heading error median %.3f deg, p95 %.3f deg\n",
      s.frames, 100 * kMinCircleVisible, 100 * s.success_rate, s.position_m.median,
      s.position_m.p95, s.heading_deg.median, s.heading_deg.p95);
  REQUIRE(s.frames >= 100);
  REQUIRE(s.position_m.count > 0);
  CHECK(s.success_rate >= gates::kMinSuccessRate);
  CHECK(s.position_m.median <= gates::kMaxPositionMedianM);
  CHECK(s.heading_deg.median <= gates::kMaxHeadingMedianDeg);
}

// [long]: the near-line admission runs under the sanitizers in the localizer's model fit
// tests.
TEST_CASE("a robot standing on a line: the line through it is admitted and the pose holds",
          "[long]") {
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer renderer(scene);
  const RadialCalibration calibration = sceneCalibration(scene);
  EvalOptions without_near;
  without_near.localizer.near_lines = false;
  const Localizer with = sceneLocalizer(scene, calibration);
  const Localizer without = sceneLocalizer(scene, calibration, without_near);
  // On the center line, a touch line and a penalty line, 0 to 20 cm beside it, any heading:
  // the line passes nearer than the noise filter's 0.3 m.
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const SuccessThresholds right;
  std::vector<FrameScore> with_scores, without_scores;
  int admitting = 0;
  // 90 frames: the p95 of 30 is their second worst, which the floor's rendering (analytic or
  // baked) moved by 3 mm without near lines and not at all with them.
  constexpr int kFrames = 90;
  for (int k = 0; k < kFrames; ++k) {
    const double beside = 0.2 * unit(rng), along = unit(rng), heading = M_PI * (2 * unit(rng) - 1);
    const Pose2 truth = k % 3 == 0   ? Pose2(beside, -6 + 12 * along, heading)
                        : k % 3 == 1 ? Pose2(-10 + 20 * along, 7.0 - beside, heading)
                                     : Pose2(8.75 + beside, -3.2 + 6.4 * along, heading);
    const cv::Mat image = renderer.render(truth, k).image;
    const Localization a = with.localize(image), b = without.localize(image);
    admitting += a.estimate.ok && a.near_lines > 0;
    with_scores.push_back(scoreFrame(
        truth, a.estimate.ok ? std::optional<Pose2>(a.estimate.field_from_robot) : std::nullopt));
    without_scores.push_back(scoreFrame(
        truth, b.estimate.ok ? std::optional<Pose2>(b.estimate.field_from_robot) : std::nullopt));
  }
  const ScoreSummary s = summarize(with_scores, right), s0 = summarize(without_scores, right);
  std::printf(
      "standing on a line, %d frames: %d admit a near line; success %.1f %% (without near lines "
      "%.1f %%), position median %.2f cm (%.2f), p95 %.2f cm (%.2f)\n",
      kFrames, admitting, 100 * s.success_rate, 100 * s0.success_rate, 100 * s.position_m.median,
      100 * s0.position_m.median, 100 * s.position_m.p95, 100 * s0.position_m.p95);
  CHECK(admitting >= 0.8 * kFrames);
  CHECK(s.success_rate >= 0.95);
  // Near lines are the finest the camera sees (1 cm per pixel at 1 m): they must not make
  // the pose worse.
  CHECK(s.position_m.median <= s0.position_m.median + 0.002);
  CHECK(s.position_m.p95 <= s0.position_m.p95 + 0.005);
}
