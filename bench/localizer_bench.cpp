// The localizer's cost per stage on rendered 1024x768 frames, next to single-threaded
// cv::Canny on the same frames in the same run, and the quality of the Canny edges
// against the renderer's line mask.
//
//   build/bin/localizer_bench [SCENE.json] [FRAMES]     (default scenes/standard.json, 30)
//
// Edge precision: the share of edge pixels within 2 px of a line-mask pixel. Edge recall:
// the share of line-mask boundary pixels (a line pixel next to a non-line pixel) within
// 2 px of an edge pixel. Medians over the frames.

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench_args.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/sim/omni_renderer.hpp"

namespace {

double median(std::vector<double> v) { return omnipitch::medianOrZero(std::move(v)); }

// Each stage's time, frame by frame (ms).
struct StageMs {
  std::vector<double> canny, chains, segments, rectify, hough, principal, circle, pose, lines, fit,
      after;

  void add(const omnipitch::Localization& r) {
    canny.push_back(r.ms.canny);
    chains.push_back(r.ms.chains);
    segments.push_back(r.ms.segments);
    rectify.push_back(r.ms.rectify);
    hough.push_back(r.ms.hough);
    principal.push_back(r.ms.principal);
    circle.push_back(r.ms.circle);
    pose.push_back(r.ms.pose);
    lines.push_back(r.ms.lines);
    fit.push_back(r.ms.fit);
    after.push_back(r.ms.afterCanny());
  }
};

// The edges' precision and recall against the line mask inside the search annulus (see
// the header), frame by frame.
struct EdgeQuality {
  std::vector<double> precision, recall;

  void add(const cv::Mat& line_mask, const cv::Mat& search, const cv::Mat& edges) {
    const cv::Mat near_kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
    cv::Mat lines = line_mask & search, near_lines, boundary, near_edges;
    cv::dilate(lines, near_lines, near_kernel);
    cv::Mat eroded;
    cv::erode(lines, eroded, cv::Mat());
    boundary = lines & ~eroded;
    cv::dilate(edges, near_edges, near_kernel);
    const int n_edges = cv::countNonZero(edges), n_boundary = cv::countNonZero(boundary);
    if (n_edges > 0) precision.push_back(double(cv::countNonZero(edges & near_lines)) / n_edges);
    if (n_boundary > 0)
      recall.push_back(double(cv::countNonZero(boundary & near_edges)) / n_boundary);
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace omnipitch;
  const omnipitch::bench::Args args = omnipitch::bench::parseArgs(
      argc, argv,
      "The localizer's cost per stage on rendered frames, next to single-threaded\n"
      "cv::Canny on the same frames in the same run (medians), and the Canny edges'\n"
      "precision and recall against the renderer's line mask.\n",
      {{"FRAMES", 30}});
  const std::string& path = args.scene;
  const int frames = args.counts[0];
  try {
    cv::setNumThreads(1);  // single-threaded: the figure the localizer is measured against
    const Scene scene = loadScene(path);
    OmniRenderer renderer(scene);
    const RadialCalibration calib = sceneCalibration(scene);
    const Localizer localizer = sceneLocalizer(scene, calib);
    const cv::Mat& mask = localizer.searchMask();
    EvalOptions paper_options;
    paper_options.localizer.model_fit = false;
    const Localizer paper = sceneLocalizer(scene, calib, paper_options);
    std::vector<double> paper_after;
    int paper_ok = 0;
    std::vector<double> canny_ref;
    StageMs t;
    EdgeQuality quality;
    int ok = 0;
    for (int i = 0; i < frames; ++i) {
      const std::size_t k =
          static_cast<std::size_t>(i) * scene.trajectory.size() / static_cast<std::size_t>(frames);
      const RenderedFrame f = renderer.render(scene.trajectory[k], static_cast<int>(k));
      // Plain cv::Canny on the grey frame, the reference cost.
      cv::Mat grey, edges;
      cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
      const auto t0 = std::chrono::steady_clock::now();
      cv::Canny(grey, edges, 40, 100, 3, true);
      canny_ref.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());

      const Localization r = localizer.localize(f.image);
      ok += r.estimate.ok ? 1 : 0;
      t.add(r);
      const Localization p = paper.localize(f.image);
      paper_after.push_back(p.ms.afterCanny());
      paper_ok += p.estimate.ok ? 1 : 0;

      quality.add(f.line_mask, mask, r.edges.edges);
    }
    std::printf("scene %s, %d frames of %d x %d, one thread\n", path.c_str(), frames,
                scene.mirror.width, scene.mirror.height);
    std::printf(
        "median ms: cv::Canny alone %.2f | localizer: canny %.2f (blur + Canny + mask), chains "
        "%.2f, "
        "segments %.2f, rectify %.2f, hough %.2f, principal %.2f, circle %.2f, pose %.2f, line "
        "hypotheses %.2f, model fit %.2f\n",
        median(canny_ref), median(t.canny), median(t.chains), median(t.segments), median(t.rectify),
        median(t.hough), median(t.principal), median(t.circle), median(t.pose), median(t.lines),
        median(t.fit));
    std::printf(
        "localizer after Canny: %.2f ms = %.2f x the cv::Canny time (goal <= 0.45); poses found "
        "%d/%d\n",
        median(t.after), median(t.after) / median(canny_ref), ok, frames);
    std::printf(
        "the paper's pipeline alone (no line hypotheses, no model fit) after Canny: %.2f ms = "
        "%.2f x the cv::Canny time; poses found %d/%d\n",
        median(paper_after), median(paper_after) / median(canny_ref), paper_ok, frames);
    std::printf("edges vs line mask (2 px): precision %.1f %%, recall %.1f %%\n",
                100 * median(quality.precision), 100 * median(quality.recall));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "localizer_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
