// The center check (calib/center_check.hpp) on rendered frames: frames through a mirror
// whose center the calibration misses by 5 px are told apart from frames it fits, with the
// offset found; a calibration whose radial law is off (the viewpoint 5 cm higher: 38 cm at
// 6 m) and whose center is right raises the alarm too, as its center alone moves to
// absorb the law's error (4.7 px): the check says the calibration misfits, and
// `calib refine` (center and law) is the remedy for both.

#include <catch2/catch.hpp>

#include <functional>
#include <optional>
#include <vector>

#include "omnipitch/calib/center_check.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("the center check: 5 px off is told and measured, a wrong height is told, a fit is not") {
  const Scene nominal = loadScene(test::sourcePath("scenes/standard.json"));
  const RadialCalibration calibration = sceneCalibration(nominal);
  const Localizer localizer = sceneLocalizer(nominal, calibration);
  const NearestLineGrid grid(FieldModel(nominal.field));
  struct Case {
    const char* what;
    std::function<void(MirrorSpec&)> change;
    std::optional<double> expect_x_px;  // the center's true offset along x; none: not a center
    bool off;
  };
  for (const Case& c : std::vector<Case>{
           {"the calibration's own mirror", [](MirrorSpec&) {}, 0.0, false},
           {"the center 5 px off", [](MirrorSpec& m) { m.cx += 5; }, 5.0, true},
           {"the viewpoint 5 cm higher", [](MirrorSpec& m) { m.viewpoint_height_m += 0.05; },
            std::nullopt, true},
       }) {
    Scene scene = nominal;
    c.change(scene.mirror);
    OmniRenderer renderer(scene);
    std::vector<RefineFrame> frames;
    constexpr std::size_t kFrames = 16;
    for (std::size_t k = 0; k < kFrames; ++k) {
      const std::size_t i = k * scene.trajectory.size() / kFrames;
      const Localization r =
          localizer.localize(renderer.render(scene.trajectory[i], static_cast<int>(i)).image);
      if (std::optional<RefineFrame> f = centerCheckFrame(r)) frames.push_back(std::move(*f));
    }
    INFO(c.what << ": " << frames.size() << " frames with a pose");
    REQUIRE(frames.size() >= kCenterCheckFrames);
    const std::optional<CenterCheck> check = checkCenter(calibration, grid, frames);
    REQUIRE(check);
    INFO("offset " << check->offset_px.transpose() << " px");
    // The refit center within a pixel of the true one, the alarm where it should be.
    constexpr double kCenterPx = 1.0;
    if (c.expect_x_px) {
      CHECK(std::abs(check->offset_px.x() - *c.expect_x_px) < kCenterPx);
      CHECK(std::abs(check->offset_px.y()) < kCenterPx);
    }
    CHECK(check->off == c.off);
  }
}

TEST_CASE("eval checks the calibration against the frames' line edges") {
  // The scene's own calibration with its center 8 px off in u: eval's center check finds
  // the 8 px; the calibration as it is passes.
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  const RadialCalibration fitted = sceneCalibration(scene);
  RadialCalibration off(fitted.center() + Eigen::Vector2d(8, 0), fitted.maxRadiusPx(),
                        fitted.coefficients());
  const auto dir = test::scratchDir("eval_center_check");
  off.save((dir / "off.json").string());
  EvalOptions options;
  options.frames = 24;
  options.check_center = true;
  const EvalResult right = evaluateScene(scene, options);
  options.calib_path = (dir / "off.json").string();
  const EvalResult wrong = evaluateScene(scene, options);
  REQUIRE(right.center_check);
  REQUIRE(wrong.center_check);
  CHECK_FALSE(right.center_check->off);
  CHECK(right.center_check->offset_px.norm() < 0.5);
  CHECK(wrong.center_check->off);
  CHECK(std::abs(wrong.center_check->offset_px.x() + 8) < 0.5);
  CHECK(std::abs(wrong.center_check->offset_px.y()) < 0.5);
  CHECK_THAT(centerCheckWarning(*wrong.center_check), Catch::Contains("calib refine"));
  CHECK(centerCheckWarning(*right.center_check).empty());
  options.check_center = false;
  CHECK_FALSE(evaluateScene(scene, options).center_check);
}
