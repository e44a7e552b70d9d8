// CI accuracy gates: the harness on short fixed-seed scenes, both Canny backends.

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>

#include "accuracy_gates.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/search_mask.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/report/plot.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

void print(const char* what, const ScoreSummary& s) {
  std::printf(
      "%s: %d frames, success %.1f %%, position median %.3f m p95 %.3f m, heading median "
      "%.3f deg p95 %.3f deg\n",
      what, s.frames, 100 * s.success_rate, s.position_m.median, s.position_m.p95,
      s.heading_deg.median, s.heading_deg.p95);
}

void checkGates(const ScoreSummary& s) {
  REQUIRE(s.frames >= 20);
  REQUIRE(s.position_m.count > 0);
  CHECK(s.success_rate >= gates::kMinSuccessRate);
  CHECK(s.position_m.median <= gates::kMaxPositionMedianM);
  CHECK(s.position_m.p95 <= gates::kMaxPositionP95M);
  CHECK(s.heading_deg.median <= gates::kMaxHeadingMedianDeg);
  CHECK(s.heading_deg.p95 <= gates::kMaxHeadingP95Deg);
}

// OpenCL must really run where CI asks for it (PoCL), not fall back silently.
bool openClRequired() {
  const char* v = std::getenv("OMNIPITCH_REQUIRE_OPENCL");
  return v != nullptr && std::string(v) == "1";
}

}  // namespace

// [long]: the sanitizers see both Canny backends in "CPU and OpenCL Canny agree..." and
// eval in "a fully hidden circle is no crash...".
TEST_CASE("standard scene: accuracy gates with CPU and OpenCL Canny", "[long]") {
  EvalOptions o;
  o.frames = 40;
  const EvalResult cpu = evaluateScene(test::sourcePath("scenes/standard.json"), o);
  print("standard, cpu, circle >= 70 % visible", cpu.visible);
  checkGates(cpu.visible);

  o.localizer.canny.backend = CannyBackend::kOpenCl;
  const EvalResult ocl = evaluateScene(test::sourcePath("scenes/standard.json"), o);
  std::printf("OpenCL Canny ran on: %s\n", ocl.canny_device.c_str());
  if (openClRequired()) CHECK(ocl.canny_device.rfind("opencl", 0) == 0);
  print("standard, opencl, circle >= 70 % visible", ocl.visible);
  checkGates(ocl.visible);
  REQUIRE(ocl.records.size() == cpu.records.size());
  int compared = 0;
  for (std::size_t k = 0; k < cpu.records.size(); ++k) {
    const FrameRecord &a = cpu.records[k], &b = ocl.records[k];
    if (!a.ok || !b.ok) continue;
    ++compared;
    // The same pose or its twin: b scored with a as the truth.
    const PoseErrors d = scoreFrame(a.estimate, b.estimate).folded;
    INFO("frame " << a.frame);
    CHECK(d.position_m <= gates::kBackendAgreementM);
    CHECK(d.heading_deg <= gates::kBackendAgreementDeg);
  }
  CHECK(compared >= 35);
}

// [long]: eval on a stress scene runs under the sanitizers in "a fully hidden circle is no
// crash...".
TEST_CASE("occlusion stress: the paper's pipeline fails as the circle disappears", "[long]") {
  EvalOptions o;
  o.frames = 60;
  o.localizer.model_fit = false;
  const EvalResult paper = evaluateScene(test::sourcePath("scenes/occlusion/stress_ring.json"), o);
  const auto where = [&](double lo, double hi) {
    std::vector<FrameScore> scores;
    for (const FrameRecord& r : paper.records) {
      if (r.circle_visible >= lo && r.circle_visible < hi) scores.push_back(r.score);
    }
    return summarize(scores, paper.right);
  };
  const ScoreSummary hidden = where(0.0, 0.3), seen = where(0.7, 1.01);
  print("paper only, circle < 30 % visible", hidden);
  print("paper only, circle >= 70 % visible", seen);
  REQUIRE(hidden.frames >= 5);
  REQUIRE(seen.frames >= 5);
  CHECK(hidden.success_rate <= gates::kPaperMaxSuccessHidden);
  CHECK(seen.success_rate >= gates::kMinSuccessRate);
  CHECK(hidden.success_rate < seen.success_rate);

  // The whole localizer on the same frames: the straight lines carry it through.
  o.localizer.model_fit = true;
  const EvalResult full = evaluateScene(test::sourcePath("scenes/occlusion/stress_ring.json"), o);
  print("full localizer, all frames", full.summary);
  checkGates(full.summary);
}

TEST_CASE("a fully hidden circle is no crash: every frame is scored with a reason") {
  EvalOptions o;
  o.localizer.model_fit = false;
  const EvalResult r = evaluateScene(test::sourcePath("scenes/occlusion/circle_100.json"), o);
  REQUIRE(r.records.size() == 1);
  CHECK(r.records[0].circle_visible < 0.01);
  if (!r.records[0].ok) CHECK(r.records[0].failure != PoseFailure::kNone);
  CHECK(r.summary.frames == 1);
}

// [long]: struts, uneven light and worn lines are drawn under the sanitizers in the
// renderer's tests, and localized on the real lab frames of the localizer's tests.
TEST_CASE("lab-like frames (struts, uneven light, worn lines): the accuracy gates hold", "[long]") {
  // As a team would: a mask from five frames at different poses (`calib mask`'s rules:
  // dark in all, an edge in all), then the scene evaluated through it.
  const std::string path = test::sourcePath("scenes/robustness/lab_like.json");
  const Scene scene = loadScene(path);
  OmniRenderer renderer(scene);
  std::vector<cv::Mat> frames;
  for (const Pose2& p : {Pose2(-6, -3, 0), Pose2(2, 1, 1.2), Pose2(7, -4, 2.8), Pose2(-3, 4, 4.4),
                         Pose2(0, -1, 5.6)}) {
    frames.push_back(renderer.render(p, 0).image);
  }
  const OmniCamera camera(scene.mirror);
  // The dark rule at 20 grey levels: the floor under the dimmest light is darker than 50.
  const StaticMask mask = staticMask(frames, camera.center(), camera.rimRadiusPx() - 4, 20, 3);
  CHECK(mask.edge_px > 0);
  EvalOptions o;
  o.frames = 40;
  o.mask_path = (test::scratchDir("lab_like_mask") / "mask.png").string();
  writePng(o.mask_path, mask.mask);
  const EvalResult r = evaluateScene(path, o);
  print("lab-like, with the mask, all frames", r.summary);
  checkGates(r.summary);
}

// [long]: the lab field's model is under the sanitizers in the field's tests and the real
// lab frames of the localizer's tests.
TEST_CASE("a 6 x 4 m lab field with a 0.6 m circle and penalty arcs: the accuracy gates hold",
          "[long]") {
  // scenes/lab6x4.json: a field 0.27 times the MSL field's length, its circle seen from
  // 0.6 m inside the default search annulus, the penalty arcs in the field model. Without
  // them in the field spec the arcs are clutter: the same 60 frames succeed, at a median
  // confidence of 0.87 instead of 0.95.
  EvalOptions o;
  o.frames = 40;
  const EvalResult r = evaluateScene(test::sourcePath("scenes/lab6x4.json"), o);
  print("lab 6 x 4 m, all frames", r.summary);
  checkGates(r.summary);
}

// The evidence checks allowing for 2 pixels of the floor (ModelFitOptions::inlier_px, off
// by default): without it the mirror-shape study's parabolic and equiangular cameras are
// refused on 40 and 37 % of the standard scene's frames, mostly as "lines beyond the
// field" (docs/sweeps.md).
TEST_CASE("cameras that are not hyperbolic: poses on 95 % of the frames, none wrong", "[long]") {
  for (const char* name : {"parabolic", "equiangular"}) {
    Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
    const std::string path = test::sourcePath(std::string("scenes/cameras/") + name + ".json");
    scene.camera = SceneCameraSpec{readJsonFile(path), path, nullptr};
    EvalOptions o;
    o.frames = 60;
    o.localizer.fit.inlier_px = 2;
    const EvalResult r = evaluateScene(scene, o);
    print(name, r.summary);
    int wrong = 0;
    for (const FrameRecord& f : r.records)
      if (f.ok && !isSuccess(f.score, r.right)) ++wrong;
    CHECK(r.summary.success_rate >= 0.95);
    CHECK(wrong == 0);
  }
}
