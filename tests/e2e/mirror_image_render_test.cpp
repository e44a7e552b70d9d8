// The mirror's image found in rendered frames alone (calib/mirror_image.hpp), against the
// camera model's own: the image of the mirror's axis and the rim's radius.

#include <catch2/catch.hpp>

#include <vector>

#include "omnipitch/calib/mirror_image.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "omnipitch/sim/scene.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("the mirror's image in rendered frames is the camera model's rim") {
  // The lab-like scene: struts across the rim, uneven light; and the standard one.
  for (const char* path : {"scenes/robustness/lab_like.json", "scenes/standard.json"}) {
    const Scene scene = loadScene(test::sourcePath(path));
    const OmniCamera camera(scene.mirror);
    OmniRenderer renderer(scene);
    std::vector<cv::Mat> frames;
    for (std::size_t k = 0; k < 6; ++k) {
      const std::size_t i = k * scene.trajectory.size() / 6;
      frames.push_back(renderer.render(scene.trajectory[i], static_cast<int>(i)).image);
    }
    const MirrorImage m = findMirrorImage(frames);
    INFO(path << ": center " << m.center_px.transpose() << " (model " << camera.center().transpose()
              << "), radius " << m.rim_radius_px << " (model " << camera.rimRadiusPx() << "), "
              << m.rays_on_rim << " of " << m.rays << " rays on the rim, rms " << m.rms_px);
    // A pixel of the rim is whole or not: its edge within a pixel, the circle's center
    // from 360 of them within a fraction of it.
    constexpr double kCenterPx = 0.5, kRimPx = 1.5;
    CHECK((m.center_px - camera.center()).norm() < kCenterPx);
    CHECK(std::abs(m.rim_radius_px - camera.rimRadiusPx()) < kRimPx);
  }
}
