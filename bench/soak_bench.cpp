// Soak: the localizer over many frames and the renderer over many frames in one process,
// with the resident memory printed as they go. A leak or a cache that grows without end
// shows as resident memory that keeps rising after the first hundreds of frames.
//
//   build/bin/soak_bench [SCENE.json] [LOCALIZED] [RENDERED]
//       (default scenes/standard.json, 20000 frames localized, 5000 rendered)
//
// The localizer runs on 64 rendered frames in turn (rendering each of 20000 would make it a
// renderer soak); the renderer renders the scene's path over and over, each frame with its
// own index (its own sensor noise).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/sim/omni_renderer.hpp"

namespace {

// VmRSS of /proc/self/status, MiB.
double residentMiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return -1;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace omnipitch;
  const omnipitch::bench::Args args = omnipitch::bench::parseArgs(
      argc, argv,
      "The localizer and the renderer over many frames in one process, with the resident\n"
      "memory printed as they go: memory that keeps rising after the first hundreds of\n"
      "frames is a leak.\n",
      {{"LOCALIZED", 20000}, {"RENDERED", 5000}});
  const std::string& path = args.scene;
  const int localized = args.counts[0];
  const int rendered = args.counts[1];
  try {
    std::printf("soak of %s: start, resident %.1f MiB\n", path.c_str(), residentMiB());
    const Scene scene = loadScene(path);
    OmniRenderer renderer(scene);
    const Localizer localizer = sceneLocalizer(scene, sceneCalibration(scene));
    const std::size_t n = scene.trajectory.size();
    std::vector<cv::Mat> frames;
    for (std::size_t k = 0; k < 64; ++k) {
      const std::size_t i = k * n / 64;
      frames.push_back(renderer.render(scene.trajectory[i], static_cast<int>(i)).image);
    }
    std::printf("64 frames rendered for the localizer: resident %.1f MiB\n", residentMiB());

    const int every = std::max(1, localized / 10);
    double first_mib = 0;
    int ok = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < localized; ++i) {
      ok += localizer.localize(frames[static_cast<std::size_t>(i) % frames.size()]).estimate.ok;
      if (i + 1 == std::min(localized, 100)) first_mib = residentMiB();
      if ((i + 1) % every == 0 || i + 1 == localized)
        std::printf("localized %6d frames (%d with a pose), %.0f s: resident %.1f MiB\n", i + 1, ok,
                    secondsSince(t0), residentMiB());
    }
    const double localized_mib = residentMiB();
    std::printf("localizer: resident %.1f MiB after 100 frames, %.1f MiB after %d (%+.1f MiB)\n",
                first_mib, localized_mib, localized, localized_mib - first_mib);

    const int every_render = std::max(1, rendered / 10);
    t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < rendered; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) % n;
      renderer.render(scene.trajectory[k], i);
      if (i + 1 == std::min(rendered, 100)) first_mib = residentMiB();
      if ((i + 1) % every_render == 0 || i + 1 == rendered)
        std::printf("rendered %5d frames, %.0f s: resident %.1f MiB\n", i + 1, secondsSince(t0),
                    residentMiB());
    }
    const double rendered_mib = residentMiB();
    std::printf("renderer: resident %.1f MiB after 100 frames, %.1f MiB after %d (%+.1f MiB)\n",
                first_mib, rendered_mib, rendered, rendered_mib - first_mib);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soak_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
