// The run-off. A lab whose carpet ends a little beyond the outer lines (field spec
// run_off_edges_m): rendered with the carpet's edge, localized with a field spec that does not
// declare it and with one that does. Measured on 40 frames of lab6x4.json: 273 points beyond the
// field undeclared, 103 declared (the rest: the base of a table 0.4-1.0 m beyond the touch line);
// every pose accepted either way, none refused for lines beyond: on this lab the edge costs
// confidence, not poses. An edge 0.12 m out lies within the margin the check leaves around the
// field (kOnFieldMarginM) and never counted.

#include <catch2/catch.hpp>

#include <cstdio>
#include <vector>

#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("a carpet edge 0.3 m beyond the lines: declared, its points no longer count") {
  Scene scene = loadScene(test::sourcePath("scenes/lab6x4.json"));
  constexpr double kEdgeM = 0.3;
  scene.field.run_off_edges_m = {kEdgeM};
  OmniRenderer renderer(scene);
  const RadialCalibration calibration = sceneCalibration(scene);
  Scene undeclared = scene;
  undeclared.field.run_off_edges_m.clear();
  const Localizer declares = sceneLocalizer(scene, calibration);
  const Localizer does_not = sceneLocalizer(undeclared, calibration);
  struct Tally {
    int accepted = 0, beyond_refusals = 0, beyond_points = 0, far_off = 0;
  };
  Tally with, without;
  constexpr std::size_t kFrames = 40;
  for (std::size_t k = 0; k < kFrames; ++k) {
    const std::size_t i = k * scene.trajectory.size() / kFrames;
    const Pose2& truth = scene.trajectory[i];
    const cv::Mat image = renderer.render(truth, static_cast<int>(i)).image;
    for (auto [localizer, tally] : {std::pair{&declares, &with}, std::pair{&does_not, &without}}) {
      const Localization r = localizer->localize(image);
      tally->accepted += r.estimate.ok;
      tally->beyond_refusals += r.estimate.failure == PoseFailure::kLinesBeyondField;
      tally->beyond_points += r.beyond.points;
      tally->far_off +=
          r.estimate.ok && scoreFrame(truth, r.estimate.field_from_robot).folded.position_m > 0.5;
    }
  }
  std::printf(
      "carpet edge %.2f m out, %zu frames: undeclared %d accepted, %d refused for lines beyond, "
      "%d points beyond; declared %d, %d, %d\n",
      kEdgeM, kFrames, without.accepted, without.beyond_refusals, without.beyond_points,
      with.accepted, with.beyond_refusals, with.beyond_points);
  CHECK(with.beyond_points < without.beyond_points);
  CHECK(with.beyond_refusals <= without.beyond_refusals);
  CHECK(with.accepted >= without.accepted);
  CHECK(with.far_off == 0);
}

// A robot stands on its field's surroundings (the outer lines plus border_m): on the
// run-off it is posed; with a spec whose run-off ends short of it, the same fit is refused
// as off the field.
TEST_CASE("a pose beyond the field's surroundings is refused as off the field") {
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer renderer(scene);
  const RadialCalibration calibration = sceneCalibration(scene);
  Scene narrow = scene;
  narrow.field.border_m = 0.3;
  const Localizer spec_as_is = sceneLocalizer(scene, calibration);
  const Localizer run_off_short = sceneLocalizer(narrow, calibration);
  const double touch_line_y = scene.field.width_m / 2;
  for (const Pose2& truth :
       {Pose2(3.0, touch_line_y + 0.6, 0.5), Pose2(-5.0, -touch_line_y - 0.7, 2.0)}) {
    const cv::Mat image = renderer.render(truth, 0).image;
    const Localization as_is = spec_as_is.localize(image);
    REQUIRE(as_is.estimate.ok);
    CHECK(scoreFrame(truth, as_is.estimate.field_from_robot).folded.position_m < 0.05);
    const Localization short_of_it = run_off_short.localize(image);
    CHECK_FALSE(short_of_it.estimate.ok);
    CHECK(short_of_it.estimate.failure == PoseFailure::kOffField);
  }
}
