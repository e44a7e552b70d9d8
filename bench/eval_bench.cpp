// End-to-end frames per second on this machine: render + Canny + localize + score, with
// the localizer on the rendering thread and on one or two threads beside it.
//
//   build/bin/eval_bench [SCENE.json] [FRAMES]     (default scenes/standard.json, 120)

#include <cstdio>
#include <exception>

#include "bench_args.hpp"
#include "omnipitch/harness/evaluation.hpp"

int main(int argc, char** argv) {
  using namespace omnipitch;
  const omnipitch::bench::Args args = omnipitch::bench::parseArgs(
      argc, argv,
      "End-to-end frames per second on this machine: render + Canny + localize + score, with the\n"
      "localizer on the rendering thread and on one or two threads beside it.\n",
      {{"FRAMES", 120}});
  const std::string& path = args.scene;
  const int frames = args.counts[0];
  try {
    std::printf("scene %s, %d frames evenly spread\n", path.c_str(), frames);
    for (const int threads : {0, 1, 2}) {
      EvalOptions o;
      o.frames = frames;
      o.threads = threads;
      const EvalResult r = evaluateScene(path, o);
      std::printf(
          "localizer threads beside the renderer %d: %.1f frames/s end to end (median ms: "
          "render %.1f, Canny %.2f, localizer after Canny %.2f); success %.1f %%\n",
          threads, r.summary.frames / r.wall_s, r.render_ms, r.canny_ms, r.localize_ms,
          100 * r.summary.success_rate);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "eval_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
