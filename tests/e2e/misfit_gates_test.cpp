// The confidence bar's CI gate: the frames of scenes/standard.json localized with a field
// spec or a calibration that does not match them (the misfit studies,
// scenes/studies/misfit_*.json). A pose that gets past the bar must still be right: within
// 0.3 m, and within the 0.5 m decided for a calibration center 10-20 px off
// (accuracy_gates.hpp). Not gated: a center 5 px off, which the whole-trajectory study
// measures (docs/localizer.md).

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "accuracy_gates.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/harness/sweep.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("a wrong field spec, calibration or mirror: no pose far off gets past the bar") {
  for (const char* param : {
           "assumed.field.scale=0.3333:1.5:8",               // a third of the size to 1.5 times
           "assumed.mirror.cx=521.5:531.5:3",                // the center 10, 15, 20 px off
           "assumed.mirror.cy=368.5:373.5:2",                // and -15, -10 px in v
           "assumed.mirror.viewpoint_height_m=0.70:0.80:3",  // 5 cm low, right, 5 cm high
           "mirror.tilt_deg=2:2:1",                          // a 2-degree tilt, not modelled
       }) {
    SweepDefinition sweep;
    sweep.scene_path = test::sourcePath("scenes/standard.json");
    sweep.params = {parseSweepParam(param)};
    sweep.frames = 30;
    for (const SweepPointResult& p : runSweep(sweep, 0, 1, [](const std::string&) {})) {
      std::printf("%s at %g: %.0f %% with a pose, worst %.2f m\n", sweep.params[0].path.c_str(),
                  p.values[0], 100 * p.with_pose_rate, p.position_max_m);
      INFO(sweep.params[0].path << " = " << p.values[0]);
      const bool center = sweep.params[0].path.rfind("assumed.mirror.c", 0) == 0;
      if (p.with_pose_rate > 0)
        CHECK(p.position_max_m <=
              (center ? gates::kMisfitCenterMaxPositionM : gates::kMisfitMaxPositionM));
      // The field and the mirror as they are: every right pose above the bar.
      const bool matches =
          (sweep.params[0].path == "assumed.field.scale" && std::abs(p.values[0] - 1.0) < 1e-6) ||
          (sweep.params[0].path == "assumed.mirror.viewpoint_height_m" &&
           std::abs(p.values[0] - 0.75) < 1e-6);
      if (matches) CHECK(p.success_rate >= gates::kMinSuccessRate);
    }
  }
}

// A calibration center 15 px off in -v: frame 152 of standard.json (the robot at (1.1, -5.0),
// the center circle in full view) was posed 11 m off, at (12.1, -5.4), its whole center
// circle laid over the goal and penalty areas, every other check passed by a little. The
// circle it saw clearly (16 votes) then lies where the field has no arc, and the pose is
// refused for it; without that check (circle_check_votes 0) it is accepted. The frame is
// drawn as the renderer drew it then, square cube faces and the analytic floor: through the
// fitted faces and the baked floor (the defaults since) no frame of the 1217 gave such a
// pose, at a center 10, 15 or 20 px off in either direction of u or v (searched by a
// throw-away test: not one frame refused for its circle).
TEST_CASE("a pose that puts a clearly seen circle where the field has none is refused") {
  Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  scene.cube_faces = CubeFaces::kSquare;
  scene.floor_shading = FloorShading::kAnalytic;
  const RadialCalibration right = sceneCalibration(scene);
  const RadialCalibration off(right.center() + Eigen::Vector2d(0, -15), right.maxRadiusPx(),
                              right.coefficients());
  OmniRenderer renderer(scene);
  const Pose2& truth = scene.trajectory.at(152);
  const cv::Mat image = renderer.render(truth, 152).image;
  EvalOptions unchecked;
  unchecked.localizer.circle_check_votes = 0;
  const Localization without = sceneLocalizer(scene, off, unchecked).localize(image);
  REQUIRE(without.estimate.ok);
  CHECK(scoreFrame(truth, without.estimate.field_from_robot).folded.position_m > 5.0);
  const Localization with = sceneLocalizer(scene, off).localize(image);
  CHECK_FALSE(with.estimate.ok);
  CHECK(with.estimate.failure == PoseFailure::kCircleOffField);
  // The calibration as it is: the right pose, its circle on the center circle.
  const Localization as_is = sceneLocalizer(scene, right).localize(image);
  REQUIRE(as_is.estimate.ok);
  CHECK(scoreFrame(truth, as_is.estimate.field_from_robot).folded.position_m < 0.05);
  CHECK(as_is.circle.votes >= LocalizerOptions().circle_check_votes);
}
