// The tracker's cost per frame after Canny, next to the single-frame localizer's and to
// single-threaded cv::Canny on the same consecutive frames, in one run.
//
//   build/bin/tracker_bench [SCENE.json] [FRAMES]     (default scenes/standard.json, 90)
//
// The tracker gets the true motion as odometry. Its cost after Canny: the localizer's
// stages 2-5 on the frame (chains to the noise filter), the fit at the prediction and the
// filter's update, and on the frames where it runs, the localizer's remaining stages.

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <numeric>
#include <vector>

#include "bench_args.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "omnipitch/tracker/tracker.hpp"

int main(int argc, char** argv) {
  using namespace omnipitch;
  const omnipitch::bench::Args args = omnipitch::bench::parseArgs(
      argc, argv,
      "The tracker's cost per frame after Canny, next to the single-frame localizer's and to\n"
      "single-threaded cv::Canny on the same consecutive frames, in one run.\n",
      {{"FRAMES", 90}});
  const std::string& path = args.scene;
  const int frames = args.counts[0];
  try {
    cv::setNumThreads(1);
    const Scene scene = loadScene(path);
    if (frames < 1 || frames > static_cast<int>(scene.trajectory.size()))
      throw InputError("FRAMES: expected 1 .. " + std::to_string(scene.trajectory.size()));
    OmniRenderer renderer(scene);
    const Localizer localizer = sceneLocalizer(scene, sceneCalibration(scene));
    Tracker tracker(localizer, TrackerOptions{}, StartHalf::kOwn);
    std::vector<double> canny_ref, single, tracked, fit_only;
    int solved = 0;
    for (int i = 0; i < frames; ++i) {
      const Pose2& truth = scene.trajectory[static_cast<std::size_t>(i)];
      const RenderedFrame f = renderer.render(truth, i);
      cv::Mat grey, edges;
      cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
      const auto t0 = std::chrono::steady_clock::now();
      cv::Canny(grey, edges, 40, 100, 3, true);
      canny_ref.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      single.push_back(localizer.localize(f.image).ms.afterCanny());
      std::optional<Pose2> odometry;
      if (i > 0) odometry = scene.trajectory[static_cast<std::size_t>(i - 1)].inverse() * truth;
      const TrackResult r = tracker.track(f.image, odometry);
      tracked.push_back(r.observation.ms.afterCanny() + r.track_ms);
      fit_only.push_back(r.track_ms);
      solved += r.solved ? 1 : 0;
    }
    const auto mean = [](const std::vector<double>& v) {
      return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    };
    const double canny = medianOrZero(canny_ref);
    std::printf("scene %s, %d consecutive frames of %d x %d, one thread\n", path.c_str(), frames,
                scene.mirror.width, scene.mirror.height);
    std::printf("cv::Canny alone: median %.2f ms\n", canny);
    std::printf("single-frame localizer after Canny: median %.2f ms (%.2f x Canny), mean %.2f ms\n",
                medianOrZero(single), medianOrZero(single) / canny, mean(single));
    std::printf(
        "tracker after Canny: median %.2f ms (%.2f x Canny), mean %.2f ms; of it the fit and "
        "update: median %.2f ms; the localizer solved %d of %d frames\n",
        medianOrZero(tracked), medianOrZero(tracked) / canny, mean(tracked), medianOrZero(fit_only),
        solved, frames);
    std::printf("tracker / single-frame localizer after Canny: median %.2f, mean %.2f\n",
                medianOrZero(tracked) / medianOrZero(single), mean(tracked) / mean(single));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tracker_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
