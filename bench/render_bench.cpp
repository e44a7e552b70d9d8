// Frames per second of the renderer at the scene's image size, with the time split into
// cube pass, warp pass, read-back and post-processing (sensor effects, mask, truth).
//
//   build/bin/render_bench [SCENE.json] [FRAMES]      (default scenes/standard.json, 60)
//
// Prints medians over the frames (the first two are warm-up and not counted), and each
// pass's fastest frame: on a shared machine the minimum moves less with the neighbours'
// load than the median, so compare changes by both, measured in one run. A scene with an
// exposure (sensor.exposure_s, motion blur) is rendered with it and without it, frame by
// frame alternately, and both medians and their ratio printed: the cost of the blur.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "omnipitch/sim/omni_renderer.hpp"

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double fastest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}
}  // namespace

int main(int argc, char** argv) {
  const omnipitch::bench::Args args = omnipitch::bench::parseArgs(
      argc, argv,
      "Frames per second of the renderer at the scene's image size, split into cube pass, warp\n"
      "pass, read-back and post-processing: medians over the frames (the first two are warm-up)\n"
      "and each pass's fastest frame.\n",
      {{"FRAMES", 60}});
  const std::string& path = args.scene;
  const int frames = args.counts[0];
  try {
    const omnipitch::Scene scene = omnipitch::loadScene(path);
    const auto t0 = std::chrono::steady_clock::now();
    omnipitch::OmniRenderer renderer(scene);
    const bool exposed = scene.sensor.exposure_s > 0;
    omnipitch::Scene sharp_scene = scene;
    sharp_scene.sensor.exposure_s = 0;
    std::optional<omnipitch::OmniRenderer> sharp;
    if (exposed) sharp.emplace(sharp_scene);
    std::vector<double> sharp_total, instants;
    const double setup_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::vector<double> cube, warp, readback, post, total;
    const int n = std::min<int>(frames + 2, static_cast<int>(scene.trajectory.size()));
    for (int i = 0; i < n; ++i) {
      // The path's frame k, as its index: an exposure follows the path around it.
      const int k = i * static_cast<int>(scene.trajectory.size() / n);
      const omnipitch::Pose2& pose = scene.trajectory[static_cast<std::size_t>(k)];
      auto s = std::chrono::steady_clock::now();
      renderer.render(pose, k);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s).count();
      if (exposed) {
        s = std::chrono::steady_clock::now();
        sharp->render(pose, k);
        if (i >= 2) {
          sharp_total.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s)
                  .count());
        }
      }
      if (i < 2) continue;
      instants.push_back(renderer.lastTiming().instants);
      const auto& t = renderer.lastTiming();
      cube.push_back(t.cube_ms);
      warp.push_back(t.warp_ms);
      readback.push_back(t.readback_ms);
      post.push_back(t.post_ms);
      total.push_back(ms);
    }
    const auto camera = omnipitch::sceneCamera(scene);
    std::printf("scene %s: %d x %d, supersample %d, %s\n", path.c_str(), camera->width(),
                camera->height(), scene.supersample, renderer.glDescription().c_str());
    // The faces' texels, columns by rows (+X, -X, +Y, -Y, +Z, -Z; 0 x 0 unused).
    std::printf("cube faces at most %d px:", renderer.cubeFacePx());
    for (const auto& [columns, rows] : renderer.cubeFaceTexels())
      std::printf(" %d x %d", columns, rows);
    std::printf("\n");
    std::printf("setup %.0f ms (ray table, geometry, shaders)\n", setup_ms);
    std::printf(
        "median over %zu frames: cube %.1f ms, warp %.1f ms, read-back %.1f ms, post %.1f ms, "
        "total %.1f ms "
        "= %.1f frames/s\n",
        total.size(), median(cube), median(warp), median(readback), median(post), median(total),
        1000.0 / median(total));
    std::printf(
        "fastest frame: cube %.1f ms, warp %.1f ms, read-back %.1f ms, post %.1f ms, "
        "total %.1f ms\n",
        fastest(cube), fastest(warp), fastest(readback), fastest(post), fastest(total));
    if (exposed) {
      std::printf(
          "exposure %.1f ms: median %.0f renderings a frame; %.1f ms a frame with it, %.1f ms "
          "without (the same frames, alternately): %.1fx\n",
          1000 * scene.sensor.exposure_s, median(instants), median(total), median(sharp_total),
          median(total) / median(sharp_total));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
