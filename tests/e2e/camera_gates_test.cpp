// End to end through cameras that are data: the localizer on frames rendered through a
// real lab's own carpet calibration (data/real/cnc-lab-2015: its 8.9 x 5.6 m field, the
// floor seen from 0.87 to 4.0 m), at random poses over that field, with that calibration
// as its own.

#include <catch2/catch.hpp>

#include <cstdio>
#include <random>
#include <vector>

#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/harness/twin.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("the lab's carpet calibration as a camera: 200 random poses of its field") {
  const Scene scene = loadScene(test::sourcePath("scenes/real/cnc-lab-2015/rendered_carpet.json"));
  OmniRenderer renderer(scene);
  const Localizer localizer = sceneLocalizer(scene, sceneCalibration(scene));
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> x(-scene.field.length_m / 2, scene.field.length_m / 2),
      y(-scene.field.width_m / 2, scene.field.width_m / 2), theta(-M_PI, M_PI);
  const SuccessThresholds right;
  std::vector<FrameScore> scores;
  double worst_accepted_m = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose2 truth(x(rng), y(rng), theta(rng));
    const Localization r = localizer.localize(renderer.render(truth, i).image);
    scores.push_back(scoreFrame(
        truth, r.estimate.ok ? std::optional<Pose2>(r.estimate.field_from_robot) : std::nullopt));
    if (scores.back().ok)
      worst_accepted_m = std::max(worst_accepted_m, scores.back().folded.position_m);
    if (!isSuccess(scores.back(), right)) {
      std::printf("  no success at (%.2f, %.2f, %.0f deg): %s (%.2f m off)\n", truth.x(), truth.y(),
                  truth.theta * 180 / M_PI,
                  r.estimate.ok ? "wrong pose" : poseFailureText(r.estimate.failure),
                  scores.back().ok ? scores.back().folded.position_m : 0.0);
    }
  }
  const ScoreSummary s = summarize(scores, right);
  std::printf(
      "lab carpet camera, %d frames: right %.1f %%, folded position median %.3f m, "
      "p95 %.3f m, heading p95 %.2f deg, worst accepted %.3f m\n",
      s.frames, 100 * s.success_rate, s.position_m.median, s.position_m.p95, s.heading_deg.p95,
      worst_accepted_m);
  // The accepted poses: within 5 cm at p95, none far off (the project's 0.5 m bar).
  CHECK(s.position_m.p95 <= 0.05);
  CHECK(worst_accepted_m <= 0.5);
  // Right poses on 98 % (the goal; 199 of 200 with seed 20261223). It was 92 %
  // while the localizer refined only its two best hypotheses by the coarse score and chose
  // among them by inliers: near a goal line the right one ranked third to ninth, and a
  // line hypothesis 0.2 m off did not refine in without the wider first refinement
  // (ModelFitOptions::hypothesis_capture_m).
  CHECK(s.success_rate >= 0.98);
}

TEST_CASE("the twin of a rendered frame explains its edges; a twin at another pose does not") {
  // A frame of the lab's field rendered through its carpet calibration is its own twin's
  // twin: the same camera, field and pose, so the edges agree but for the sensor's noise
  // and blur. The same frame against a twin 0.3 m off shows what a gap looks like.
  const Scene scene = loadScene(test::sourcePath("scenes/real/cnc-lab-2015/rendered_carpet.json"));
  OmniRenderer renderer(scene);
  const RadialCalibration calibration = sceneCalibration(scene);
  const Localizer localizer = sceneLocalizer(scene, calibration);
  const Pose2 truth(0.4, -0.3, 0.5);
  const cv::Mat frame = renderer.render(truth, 0).image;
  Localization l = localizer.localize(frame);
  REQUIRE(l.estimate.ok);
  TwinOptions options;
  options.viewpoint_height_m = 0.8;
  const TwinResult same =
      makeTwin(frame, l, localizer.searchMask(), calibration, scene.field, options);
  l.estimate.field_from_robot = Pose2(truth.x() + 0.3, truth.y(), truth.theta);
  const TwinResult off =
      makeTwin(frame, l, localizer.searchMask(), calibration, scene.field, options);
  const auto share = [](int part, int whole) { return whole > 0 ? double(part) / whole : 0.0; };
  std::printf(
      "twin of a rendered frame: twin's edges matched %.1f %%, frame's explained %.1f %%; "
      "0.3 m off: %.1f %%, %.1f %%\n",
      100 * share(same.all.twin_matched, same.all.twin_edges),
      100 * share(same.all.frame_explained, same.all.frame_edges),
      100 * share(off.all.twin_matched, off.all.twin_edges),
      100 * share(off.all.frame_explained, off.all.frame_edges));
  CHECK(same.all.twin_edges > 1000);
  CHECK(share(same.all.twin_matched, same.all.twin_edges) >= 0.95);
  CHECK(share(same.all.frame_explained, same.all.frame_edges) >= 0.95);
  CHECK(share(off.all.frame_explained, off.all.frame_edges) <= 0.5);
  CHECK(same.side_by_side.cols == 2 * frame.cols);
}
