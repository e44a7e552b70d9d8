// The renderer through cameras that are data (scene key `camera`): every shipped camera's
// line pixels back-project, through that camera's own model, onto painted lines; and one
// camera described twice (the hyperbolic mirror as a traced profile, and as a calibration
// fitted to it) renders the frame the closed form renders.

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

Scene plainScene() {
  Scene s = loadScene(test::sourcePath("scenes/standard.json"));
  s.robots.clear();
  s.clutter.clear();
  s.ball_m.reset();
  s.sensor.noise_sigma = 0;
  return s;
}

void useCamera(Scene* s, const nlohmann::json& json, const std::string& source) {
  s->camera = SceneCameraSpec{json, source, nullptr};
  s->mirror_path.clear();
}

// How two renderings of one pose agree inside `radius_px` of the image center: the share
// of line pixels (either mask) that both masks mark, and the mean grey difference.
struct Agreement {
  double mask_share, mean_grey;
};
Agreement agreement(const RenderedFrame& a, const RenderedFrame& b, const Eigen::Vector2d& center,
                    double radius_px) {
  cv::Mat ga, gb;
  cv::cvtColor(a.image, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.image, gb, cv::COLOR_BGR2GRAY);
  long both = 0, either = 0, n = 0;
  double grey = 0;
  for (int v = 0; v < ga.rows; ++v) {
    for (int u = 0; u < ga.cols; ++u) {
      if ((Eigen::Vector2d(u, v) - center).norm() > radius_px) continue;
      const bool la = a.line_mask.at<std::uint8_t>(v, u) > 0,
                 lb = b.line_mask.at<std::uint8_t>(v, u) > 0;
      both += la && lb;
      either += la || lb;
      grey += std::abs(ga.at<std::uint8_t>(v, u) - gb.at<std::uint8_t>(v, u));
      ++n;
    }
  }
  return {either > 0 ? static_cast<double>(both) / either : 0.0, grey / n};
}

const Pose2 kPoses[] = {Pose2(0.5, 0.3, 0.17), Pose2(-4.0, -2.5, 2.1)};

}  // namespace

TEST_CASE("every shipped camera's line pixels back-project onto painted lines", "[gl]") {
  const std::string name = GENERATE("hyperbolic", "spherical", "conical", "equiangular",
                                    "constant_resolution", "parabolic");
  const std::string path = test::sourcePath("scenes/cameras/" + name + ".json");
  Scene scene = plainScene();
  scene.goal_asset.clear();
  useCamera(&scene, readJsonFile(path), path);
  OmniRenderer renderer(scene);
  const std::shared_ptr<const CameraModel> cam = sceneCamera(scene);
  const FieldModel field(scene.field);
  for (const Pose2& pose : kPoses) {
    const RenderedFrame f = renderer.render(pose, 0);
    int marked = 0, on_paint = 0;
    for (int v = 0; v < f.line_mask.rows; ++v) {
      for (int u = 0; u < f.line_mask.cols; ++u) {
        if (!f.line_mask.at<std::uint8_t>(v, u)) continue;
        const Eigen::Vector2d px(u, v);
        const auto p = cam->pixelToFloor(px), pu = cam->pixelToFloor(px + Eigen::Vector2d(1, 0)),
                   pv = cam->pixelToFloor(px + Eigen::Vector2d(0, 1));
        if (!p || !pu || !pv) continue;  // astride the rim or the horizon
        // Within one pixel's floor footprint of paint.
        const double footprint = std::max((*pu - *p).norm(), (*pv - *p).norm());
        ++marked;
        if (field.distanceToNearestPaint(pose * *p) <= footprint + 1e-9) ++on_paint;
      }
    }
    std::printf(
        "%s camera, pose (%.1f, %.1f): %d mask pixels, %.3f%% within a footprint of paint\n",
        name.c_str(), pose.x(), pose.y(), marked, 100.0 * on_paint / marked);
    CHECK(marked > 1000);
    CHECK(on_paint == marked);
  }
}

TEST_CASE("one camera described twice renders the same frame", "[gl]") {
  // The default hyperbolic mirror in closed form, as a profile traced by exact reflection,
  // and as a radial calibration fitted to it (degree 14: 0.1 mm off out to 10 m) seen from
  // its viewpoint, with the mirror's rim for the vignetting. The calibration says nothing
  // beyond its reach (10 m, 318.5 px): compared inside it, less 3 px.
  const Scene closed_scene = plainScene();
  const OmniCamera closed(closed_scene.mirror);
  const std::string kind = GENERATE("profile", "calibration");
  Scene scene = plainScene();
  double radius = closed.rimRadiusPx();
  if (kind == "profile") {
    const std::string path = test::sourcePath("scenes/cameras/hyperbolic.json");
    useCamera(&scene, readJsonFile(path), path);
  } else {
    const CalibrationFit fit = calibrateCamera(closed, 14, 10.0);
    REQUIRE(fit.max_abs_m < 2e-4);
    const auto path = test::scratchDir("camera_described_twice") / "calib.json";
    fit.calibration.save(path.string());
    useCamera(&scene,
              {{"kind", "calibration"},
               {"calibration", path.string()},
               {"viewpoint_height_m", closed.spec().viewpoint_height_m},
               {"width", closed.width()},
               {"height", closed.height()},
               {"rim_radius_px", closed.rimRadiusPx()}},
              "test");
    radius = fit.calibration.maxRadiusPx() - 3;
  }
  OmniRenderer a(closed_scene), b(scene);
  for (const Pose2& pose : kPoses) {
    const Agreement g = agreement(a.render(pose, 0), b.render(pose, 0), closed.center(), radius);
    std::printf("%s, pose (%.1f, %.1f): line masks agree on %.3f%%, mean grey difference %.3f\n",
                kind.c_str(), pose.x(), pose.y(), 100 * g.mask_share, g.mean_grey);
    CHECK(g.mask_share >= 0.995);
    CHECK(g.mean_grey <= 2.0);
  }
}
