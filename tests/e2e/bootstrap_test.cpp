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
        "bootstrap %s: degree %d, law %s; center off %.2f px; floor 1-5 m: start %.1f cm, refined "
        "%.1f cm; %d "
        "of %zu poses within 5 cm; refusal '%s'\n",
        mirror.c_str(), c.degree(), r.chosen.law.describe().c_str(), center_px, 100 * start_m,
        100 * floor_m, right, truths.size(), r.refusal.c_str());
    // New frames localized through the result and through the camera's own calibration.
    const std::vector<Pose2> others = randomPoses(scene.field, 12, 11);
    LocalizerSetup setup;
    setup.image_size = frames.front().size();
    setup.rim_px = camera.rimRadiusPx();
    setup.options = options.localizer;  // the bootstrap's own (fit.inlier_px, say)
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

// The two mirrors that are not hyperbolic. Their far floor spans 30-60 cm a pixel at 8 m, so
// the localizer takes 2 pixels of it, in its checks and its refinement (fit.inlier_px and
// refine_inlier_px; the reference calibration is localized so too), and the bootstrap tries
// the viewpoint's heights 0.35-1.2 m only (BootstrapOptions::min_height_m): without that,
// laws 2.4-2.7 times too large won the field score on both, and with the upper bound alone
// one 3 times too small. The polynomial's degree is chosen by the bootstrap (kAutoDegree:
// 10 for the equiangular mirror, 12 for the tangent camera, 8 for the two hyperbolic ones).
// Measured at each degree (center off, floor error within 1-5 m, new frames' median
// bootstrapped / true):
//
//   equiangular  degree 8: 0.06 px, 4.9 cm, 2.90 / 2.86 cm (the floor fails)
//                degree 10: 0.02 px, 1.4 cm, 2.42 / 2.86 cm
//                degree 12: 0.04 px, 2.9 cm, 2.96 / 2.86 cm (the floor fails)
//   tangent      degree 8: 4.4 cm (the floor fails)
//                degree 10: 0.01 px, 1.9 cm, 3.21 / 2.69 cm (new frames 0.02 cm over)
//                degree 12: 0.02 px, 1.4 cm, 3.08 / 2.69 cm
//
// A camera of the law teams fit to their mirrors, d = a tan(b rho) (a 0.75 m, 1 / b 220 px,
// as a degree-10 polynomial to 10 m), seen from 0.75 m.
TEST_CASE("calib bootstrap through a camera of the law d = a tan(b rho)") {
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
  options.localizer.fit.inlier_px = 2;  // its far floor spans 39 cm a pixel at 8 m
  options.localizer.fit.refine_inlier_px = 2;
  bootstrapThrough(scene, "tangent", options);
}

// The equiangular mirror of scenes/cameras/ (its law: equiangular s 2.40, B 712 px, A 0.78 m
// fits it within 0.8 cm to 6 m; the bootstrap finds another of the family's near-equivalent
// laws, s 0.50, B 206 px, A 0.41 m, and the joint fit takes the polynomial to the mirror).
TEST_CASE("calib bootstrap through the equiangular mirror") {
  Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  const std::string equiangular = test::sourcePath("scenes/cameras/equiangular.json");
  scene.camera = SceneCameraSpec{readJsonFile(equiangular), equiangular, nullptr};
  BootstrapOptions options;
  options.localizer.fit.inlier_px = 2;
  options.localizer.fit.refine_inlier_px = 2;
  bootstrapThrough(scene, "equiangular", options);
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
