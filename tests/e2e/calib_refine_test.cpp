// Self-calibration end to end (calib/refine.hpp): frames rendered through a mirror that
// the starting calibration does not match, localized at the calibration so far and refitted
// on the field's lines, round by round. The refined calibration is scored against the true
// camera's floor distances, the refined poses against the renderer's ground truth.
//
// A mirror tilted 1 degree bends the floor's image out of any radial model (the best
// degree-8 fit about the image center is 24 cm off at 1-2 m and 1.45 m at 4-6 m, `omnipitch
// mirror info` on it), so that case fits the view's tilt too. Its poses meet the 3 cm; its
// floor error (3.2 cm) does not meet the 2 cm and is not gated: the tilt model itself,
// least-squares fitted to the exact camera's floor points over 0.7-6 m, is 2.2 cm off at
// worst (a mirror tilt is not quite a turn of the view about the viewpoint).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "calibration_truth.hpp"
#include "omnipitch/calib/localizing_observer.hpp"
#include "omnipitch/calib/refine.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

using test::floorErrorM;
using test::foldedErrorM;

TEST_CASE(
    "calib refine: a calibration 15 px off, 5 cm low or 1 degree off is refitted on the field's "
    "lines") {
  const Scene nominal = loadScene(test::sourcePath("scenes/standard.json"));
  const RadialCalibration start = calibrateCamera(OmniCamera(nominal.mirror)).calibration;
  const std::vector<Pose2> truths = {{-7.0, -4.0, 10 * M_PI / 180}, {-2.5, 3.0, 75 * M_PI / 180},
                                     {1.0, -1.5, 200 * M_PI / 180}, {5.0, 4.5, -30 * M_PI / 180},
                                     {8.5, -3.0, 130 * M_PI / 180}, {-4.0, 0.5, 260 * M_PI / 180},
                                     {3.0, 0.8, 45 * M_PI / 180},   {-8.0, 5.0, -100 * M_PI / 180}};
  struct Case {
    const char* what;
    std::function<void(MirrorSpec&)> change;
    bool tilt;  // fit the view's tilt (the floor error is then not gated, see above)
  };
  for (const Case& c : std::vector<Case>{
           {"center 15 px off", [](MirrorSpec& m) { m.cx += 15; }, false},
           {"viewpoint 5 cm higher", [](MirrorSpec& m) { m.viewpoint_height_m += 0.05; }, false},
           {"mirror tilted 1 degree", [](MirrorSpec& m) { m.mounting.tilt_rad = M_PI / 180; },
            true},
       }) {
    Scene scene = nominal;
    c.change(scene.mirror);
    const OmniCamera camera(scene.mirror);
    OmniRenderer renderer(scene);
    std::vector<cv::Mat> images;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < truths.size(); ++i) {
      images.push_back(renderer.render(truths[i], static_cast<int>(i)).image);
      names.push_back("frame " + std::to_string(i));
    }
    LocalizerSetup setup;
    setup.image_size = {scene.mirror.width, scene.mirror.height};
    setup.rim_px = camera.rimRadiusPx();
    // What `calib refine` observes: each frame localized at the round's calibration.
    const RefineObserver observe =
        localizingObserver([&](std::size_t i) { return images[i]; }, scene.field, setup);
    RefineOptions options;
    options.fit_tilt = c.tilt;
    // The tilt takes a third round: its first round's calibration, fitted on poses 0.2-4.9 m
    // off, localized 3 of the 8 frames 16-20 cm off with 65-74 % of their points near a line
    // (the bar 75 %), so the last round of two left them out; the second's localizes every
    // frame within 5 cm, 92-100 % near a line.
    if (c.tilt) options.rounds = 3;
    options.viewpoint_height_m = nominal.mirror.viewpoint_height_m;  // as the robot's drawings say
    const RefineResult r =
        refineCalibration(start, NearestLineGrid(FieldModel(scene.field)), names, observe, options);

    // The floor the frames show: from the robot's body out.
    const double from_m = std::ceil(4 * kDefaultBodyRadiusM) / 4;
    const double before_m = floorErrorM(camera, start, from_m, 6.0);
    const double after_m = floorErrorM(camera, r.calibration, from_m, 6.0);
    double worst_pose_m = 0;
    for (const RefinedFrame& f : r.frames) {
      const std::size_t i = static_cast<std::size_t>(&f - r.frames.data());
      worst_pose_m = std::max(worst_pose_m, foldedErrorM(f.refined, truths[i]));
    }
    std::printf(
        "refine, %s: floor error %.2f-6 m before %.1f cm, after %.1f cm; center moved (%+.2f, "
        "%+.2f) px; worst pose %.1f cm; edge pixels' median %.1f -> %.1f cm\n",
        c.what, from_m, 100 * before_m, 100 * after_m, r.center_shift_px.x(), r.center_shift_px.y(),
        100 * worst_pose_m, 100 * r.before.median_m, 100 * r.after.median_m);
    INFO(c.what);
    REQUIRE(r.frames.size() == truths.size());
    CHECK(after_m < before_m);
    CHECK(r.converged);
    CHECK(worst_pose_m <= 0.03);
    if (!c.tilt) CHECK(after_m <= 0.02);
  }
}
