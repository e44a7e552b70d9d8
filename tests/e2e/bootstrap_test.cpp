// A calibration from field frames alone (calib/bootstrap.hpp): frames rendered through each
// shipped mirror at seeded random poses, no calibration given; the result scored against
// the true camera (its center, its floor distances) and the frames' poses against the
// renderer's ground truth.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "calibration_truth.hpp"
#include "omnipitch/calib/bootstrap.hpp"
#include "omnipitch/calib/radial_law.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "omnipitch/sim/scene.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

// Seeded poses on the field, at least 1 m inside its outer lines.
std::vector<Pose2> randomPoses(const FieldSpec& field, int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> x(-field.length_m / 2 + 1, field.length_m / 2 - 1);
  std::uniform_real_distribution<double> y(-field.width_m / 2 + 1, field.width_m / 2 - 1);
  std::uniform_real_distribution<double> theta(-M_PI, M_PI);
  std::vector<Pose2> poses;
  for (int i = 0; i < count; ++i) {
    const double px = x(random), py = y(random);
    poses.emplace_back(px, py, theta(random));
  }
  return poses;
}

}  // namespace

// Frames through `scene`'s camera, bootstrapped; scored against that camera.
void bootstrapThrough(const Scene& scene, const std::string& mirror,
                      const BootstrapOptions& options = {}) {
  {
    const std::shared_ptr<const CameraModel> camera_model = sceneCamera(scene);
    const CameraModel& camera = *camera_model;
    OmniRenderer renderer(scene);
    const std::vector<Pose2> truths = randomPoses(scene.field, 12, 7);
    std::vector<cv::Mat> frames;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < truths.size(); ++i) {
      frames.push_back(renderer.render(truths[i], static_cast<int>(i)).image);
      names.push_back("frame " + std::to_string(i));
    }
    const BootstrapResult r = bootstrapCalibration(frames, names, scene.field, options);
    REQUIRE(r.refined);
    const RadialCalibration& c = r.refined->calibration;
    const double center_px = (c.center() - camera.center()).norm();
    const double floor_m = test::floorErrorM(camera, c, 1.0, 5.0);
    const double start_m = test::floorErrorM(camera, *r.start, 1.0, 5.0);
    int right = 0;
    for (std::size_t i = 0; i < truths.size(); ++i) {
      const BootstrapFrame& f = r.frames[i];
      const double e =
          std::min((f.pose.t - truths[i].t).norm(), (f.pose.centerTwin().t - truths[i].t).norm());
      if (f.posed && e < 0.05) ++right;
    }
    std::printf(
        "bootstrap %s: law %s; center off %.2f px; floor 1-5 m: start %.1f cm, refined %.1f cm; %d "
        "of %zu poses within 5 cm; refusal '%s'\n",
        mirror.c_str(), r.chosen.law.describe().c_str(), center_px, 100 * start_m, 100 * floor_m,
        right, truths.size(), r.refusal.c_str());
    // New frames localized through the result and through the camera's own calibration.
    const std::vector<Pose2> others = randomPoses(scene.field, 12, 11);
    LocalizerSetup setup;
    setup.image_size = frames.front().size();
    setup.rim_px = camera.rimRadiusPx();
    const Localizer bootstrapped = makeLocalizer(c, scene.field, setup);
    const Localizer reference = makeLocalizer(sceneCalibration(scene), scene.field, setup);
    std::vector<double> errors[2];
    for (std::size_t i = 0; i < others.size(); ++i) {
      const cv::Mat image = renderer.render(others[i], static_cast<int>(100 + i)).image;
      for (int k = 0; k < 2; ++k) {
        const Localization l = (k == 0 ? bootstrapped : reference).localize(image);
        errors[k].push_back(
            l.estimate.ok ? test::foldedErrorM(l.estimate.field_from_robot, others[i]) : INFINITY);
      }
    }
    const double median_bootstrapped = quantile(errors[0], 0.5),
                 median_reference = quantile(errors[1], 0.5);
    std::printf(
        "  new frames: median error %.2f cm bootstrapped, %.2f cm with the camera's calibration\n",
        100 * median_bootstrapped, 100 * median_reference);
    CHECK(median_bootstrapped <= median_reference + 0.005);
    CHECK(r.refusal.empty());
    CHECK(center_px <= 1.0);
    CHECK(floor_m <= 0.02);
  }
}

TEST_CASE("calib bootstrap: a calibration from rendered field frames alone, through each mirror") {
  for (const char* mirror : {"scenes/mirrors/default.json", "scenes/mirrors/narrow_lens.json"}) {
    Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
    scene.mirror = loadMirrorSpec(test::sourcePath(mirror));
    bootstrapThrough(scene, mirror);
  }
}

// A camera of the law teams fit to their mirrors, d = a tan(b rho) (a 0.75 m, 1 / b 220 px,
// as a degree-10 polynomial to 10 m), seen from 0.75 m; its far floor spans 39 cm a pixel
// at 8 m, so the evidence checks take 2 pixels of it (fit.inlier_px), and the bootstrap runs
// at degree 10 (the camera's own law fitted at degree 8 is 9.5 cm off within 5 m). A goal
// still, hidden ([.]: run it by name). Measured with the 2 pixels in the refinement's
// tolerance too (not on main: the blurred fast_turns track's median doubled): the grid's
// nearest law (B 215.9 px) poses 7 of 12 frames at its best scale (A 0.57 m), the polish
// takes it to B 219.4 px, A 0.72 m; the center 0.01 px off, the floor 1.8 cm within 5 m, new
// frames 3.22 cm at the median against 2.69 cm through the camera's own calibration (0.03
// cm beyond the goal's 0.5). With the pixels in the checks alone, as on main: laws 2.7
// times too large win the scores, and the result poses 1 frame.
TEST_CASE("calib bootstrap through a camera of the law d = a tan(b rho)", "[.][goal]") {
  Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  RadialLaw tangent;
  tangent.family = RadialLawFamily::kTangent;
  tangent.scale_m = 0.75;
  tangent.scale_px = 220;
  const CalibrationFit fit = tangent.toCalibration({511.5, 383.5}, 340, 10, 10.0);
  const auto path = test::scratchDir("bootstrap_tangent") / "tangent.json";
  fit.calibration.save(path.string());
  scene.camera = SceneCameraSpec{{{"kind", "calibration"},
                                  {"calibration", path.string()},
                                  {"viewpoint_height_m", 0.75},
                                  {"width", 1024},
                                  {"height", 768},
                                  {"rim_radius_px", 364}},
                                 "tangent",
                                 nullptr};
  BootstrapOptions options;
  options.degree = 10;
  options.localizer.fit.inlier_px = 2;  // its far floor spans 39 cm a pixel at 8 m
  bootstrapThrough(scene, "tangent", options);
}

// Issue 31's goal for the equiangular mirror, not met yet, so hidden ([.]: run it by name).
// Measured: no shape on the grid near the mirror's law (equiangular s 2.40, B 712 px, A
// 0.78 m fits it within 0.8 cm to 6 m) is among the best aligned (the alignment of every
// shape lies within 0.125 .. 0.127 on these frames), and the polish climbs from the best
// scored ones to laws 2.4 times too large (A 1.86 m), which pose 5 of the 12 frames
// wrongly: the center 3.3 px off, no pose within 5 cm.
TEST_CASE("calib bootstrap through the equiangular mirror", "[.][goal]") {
  Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  const std::string equiangular = test::sourcePath("scenes/cameras/equiangular.json");
  scene.camera = SceneCameraSpec{readJsonFile(equiangular), equiangular, nullptr};
  bootstrapThrough(scene, "equiangular");
}

TEST_CASE("calib bootstrap: frames that do not fix the center are refused") {
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  const OmniCamera camera(scene.mirror);
  OmniRenderer renderer(scene);
  const auto render = [&](const std::vector<Pose2>& poses) {
    std::vector<cv::Mat> frames;
    for (std::size_t i = 0; i < poses.size(); ++i)
      frames.push_back(renderer.render(poses[i], static_cast<int>(i)).image);
    return frames;
  };
  const auto names = [](std::size_t n) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back("frame " + std::to_string(i));
    return out;
  };
  SECTION("one frame") {
    const std::vector<cv::Mat> frames = render({{1.0, -1.5, 0.3}});
    CHECK_THROWS_WITH(bootstrapCalibration(frames, names(1), scene.field),
                      Catch::Contains("1 frame(s)") && Catch::Contains("distinct poses"));
  }
  SECTION("frames at one pose, the robot jittering in place") {
    std::vector<Pose2> poses;
    for (int i = 0; i < 5; ++i) poses.emplace_back(1.0 + 0.01 * i, -1.5 - 0.01 * i, 0.3 + 0.01 * i);
    const BootstrapResult r = bootstrapCalibration(render(poses), names(5), scene.field);
    CHECK_THAT(r.refusal, Catch::Contains("the center") && Catch::Contains("1 distinct pose"));
  }
  SECTION("frames along one line are not degenerate") {
    // Driving along a line the robot sees the field's lines at other distances and
    // bearings frame by frame, which a center offset distorts differently from a pose.
    std::vector<Pose2> poses;
    for (int i = 0; i < 6; ++i) poses.emplace_back(-6.0 + 2.4 * i, -3.0, 0.0);
    const BootstrapResult r = bootstrapCalibration(render(poses), names(6), scene.field);
    REQUIRE(r.refined);
    const double center_px = (r.refined->calibration.center() - camera.center()).norm();
    std::printf("bootstrap along one line: center off %.2f px, floor 1-5 m %.1f cm, refusal '%s'\n",
                center_px, 100 * test::floorErrorM(camera, r.refined->calibration, 1.0, 5.0),
                r.refusal.c_str());
    CHECK(r.refusal.empty());
    CHECK(center_px <= 1.0);
  }
}
