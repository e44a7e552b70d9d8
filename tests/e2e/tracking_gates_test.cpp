// The tracker's CI gates on the tracking scenes (scenes/tracking/), through the harness's
// track mode: frames in order, the scene's odometry and heading sensor, errors unfolded.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "accuracy_gates.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

EvalResult track(const std::string& scene, int frames) {
  EvalOptions o;
  o.track = true;
  o.frames = frames;
  const EvalResult r = evaluateScene(test::sourcePath(scene), o);
  const ScoreSummary& s = r.summary;
  const TrackSummary& t = r.track_summary;
  std::printf(
      "%s, %d frames tracked: success %.1f %%, unfolded position median %.3f / p95 %.3f / max "
      "%.3f m, heading p95 %.2f deg; right half %.1f %% after the first second; lost %d, "
      "relocalized %d; tracker %.2f ms after Canny\n",
      scene.c_str(), s.frames, 100 * s.success_rate, s.position_m.median, s.position_m.p95,
      s.position_m.max, s.heading_deg.p95, 100 * t.right_half_share_after_1s, t.frames_lost,
      t.relocalizations, r.localize_ms);
  for (const KidnapRecovery& k : t.kidnaps)
    std::printf("  kidnap at %d%s: right again after %d frames\n", k.frame,
                k.mirrored ? " (mirrored)" : "", k.frames_to_recovery);
  return r;
}

// The true travel up to each record: in all, and along the robot's y (sideways).
struct Travel {
  double total_m = 0, sideways_m = 0;
};
std::vector<Travel> travelled(const std::vector<FrameRecord>& records) {
  std::vector<Travel> out(records.size());
  for (std::size_t i = 1; i < records.size(); ++i) {
    const Eigen::Vector2d step = records[i - 1].truth.inverse() * records[i].truth.t;
    out[i].total_m = out[i - 1].total_m + step.norm();
    out[i].sideways_m = out[i - 1].sideways_m + std::abs(step.y());
  }
  return out;
}

}  // namespace

TEST_CASE("tracking the standard path with odometry: centimetres, always the right half") {
  const EvalResult r = track("scenes/tracking/standard_odometry.json", 150);
  REQUIRE(r.summary.frames == 150);
  CHECK(r.summary.with_pose == 150);
  CHECK(r.summary.position_m.p95 <= gates::kTrackMaxPositionP95M);
  CHECK(r.summary.heading_deg.p95 <= gates::kTrackMaxHeadingP95Deg);
  CHECK(r.track_summary.right_half_share_after_1s >= gates::kTrackMinRightHalf);
  CHECK(r.track_summary.frames_lost == 0);
}

TEST_CASE("long occlusion: robots driving with the camera robot hide the circle, the track holds") {
  // The circle is hidden (under 30 % in view) in 77 % of the frames, for stretches of 3.8 s.
  const EvalResult r = track("scenes/tracking/long_occlusion.json", 300);
  CHECK(r.visible.frames < r.summary.frames / 2);  // the occlusion is there
  CHECK(r.summary.with_pose == r.summary.frames);
  CHECK(r.summary.position_m.p95 <= gates::kTrackMaxPositionP95OccludedM);
  CHECK(r.track_summary.frames_lost == 0);
  CHECK(r.track_summary.right_half_share_after_1s >= gates::kTrackMinRightHalf);
}

TEST_CASE("a kidnap and a mirrored kidnap (heading sensor on): right again within a second") {
  const EvalResult r = track("scenes/tracking/kidnaps.json", 200);
  REQUIRE(r.track_summary.kidnaps.size() == 2);
  CHECK_FALSE(r.track_summary.kidnaps[0].mirrored);
  CHECK(r.track_summary.kidnaps[1].mirrored);
  for (const KidnapRecovery& k : r.track_summary.kidnaps) {
    INFO("kidnap at frame " << k.frame);
    CHECK(k.frames_to_recovery >= 0);
    CHECK(k.frames_to_recovery <= gates::kTrackMaxFramesToRecovery);
  }
}

TEST_CASE("bad odometry (10 % scale error, drift, slipping wheels): the lines calibrate it") {
  // Its first 450 frames (28 m of travel), both slips among them (x1.6 for 15 frames from
  // frame 40, x0.4 for 20 from frame 100). The robot drives forward only until frame 380
  // (24 m), then sideways too.
  const EvalResult r = track("scenes/tracking/bad_odometry.json", 450);
  CHECK(r.summary.with_pose == r.summary.frames);
  CHECK(r.track_summary.right_half_share_after_1s >= gates::kTrackMinRightHalf);
  CHECK(r.summary.position_m.max <= gates::kTrackMaxPositionSlipM);
  // The wheels report 1.1 times the true distance along each of the robot's axes: the scale
  // along x within 1 % of it from 10 m of travel (frame 150) on; along y, which no motion
  // shows until the robot moves sideways, from its first 2 m of sideways travel on.
  double worst_x = 0, worst_y = 0;
  int from_y = -1;
  const std::vector<Travel> travel = travelled(r.records);
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    const FrameRecord& f = r.records[i];
    if (from_y < 0 && travel[i].sideways_m >= 2.0) from_y = f.frame;
    if (!f.ok) continue;
    if (f.frame >= 150) worst_x = std::max(worst_x, std::abs(f.odometry_scale.x() - 1.1));
    if (from_y >= 0) worst_y = std::max(worst_y, std::abs(f.odometry_scale.y() - 1.1));
  }
  std::printf(
      "  scale along x after 10 m: at most %.4f off 1.1; along y after 2 m sideways (frame %d): "
      "%.4f; at the end %.4f / %.4f, drift %.3f deg/m (true 0.5)\n",
      worst_x, from_y, worst_y, r.track_summary.odometry_scale.x(),
      r.track_summary.odometry_scale.y(), r.track_summary.odometry_drift_rad_per_m * 180 / M_PI);
  CHECK(worst_x <= 0.011);
  REQUIRE(from_y >= 0);  // the robot moved sideways
  CHECK(worst_y <= 0.011);
}

TEST_CASE("bad odometry on a path no option was chosen on: the goals hold, the scales settle") {
  // scenes/tracking/other_path.json (make_other_path.py): ten seeded waypoints, the robot
  // moving sideways and backwards too, the wheels reporting 0.9 times the true motion,
  // -0.5 deg/m of drift, slips of 1 s (x1.6 from frame 150, x0.4 from 400). All 922 frames.
  const EvalResult r = track("scenes/tracking/other_path.json", 922);
  REQUIRE(r.summary.frames == 922);
  CHECK(r.summary.with_pose == r.summary.frames);
  CHECK(r.track_summary.right_half_share_after_1s >= gates::kTrackMinRightHalf);
  CHECK(r.summary.position_m.p95 <= gates::kTrackMaxPositionP95M);
  CHECK(r.summary.position_m.max <= gates::kTrackMaxPositionSlipM);
  // Both scales within 1 % of 0.9: along x from 10 m of travel on, along y from 20 m (it
  // sits 1.0-1.6 % off until 15 m, docs/tracker.md; measured: 0.52 % and 0.47 %).
  double worst_x = 0, worst_y = 0;
  const std::vector<Travel> travel = travelled(r.records);
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    const FrameRecord& f = r.records[i];
    if (!f.ok) continue;
    if (travel[i].total_m >= 10) worst_x = std::max(worst_x, std::abs(f.odometry_scale.x() - 0.9));
    if (travel[i].total_m >= 20) worst_y = std::max(worst_y, std::abs(f.odometry_scale.y() - 0.9));
  }
  std::printf("  scale along x after 10 m: at most %.4f off 0.9; along y after 20 m: %.4f\n",
              worst_x, worst_y);
  CHECK(worst_x <= 0.009);
  CHECK(worst_y <= 0.009);
  CHECK(r.track_summary.odometry_drift_rad_per_m * 180 / M_PI == Approx(-0.5).margin(0.1));
}

TEST_CASE("3 m/s and 360 deg/s turns under a 10 ms exposure: the track holds through the blur") {
  // scenes/tracking/fast_turns.json: 1.5 m legs with a half turn each (15 frames a leg: 3.0
  // m/s and 360 deg/s), the shutter open 10 ms (motion blur of up to 23 px at the rim,
  // 15 renderings a frame): its first 90 frames, 6 legs, out along the field. Measured: p95
  // 3.5 cm, max 7.1 cm, and the same on its first 165 frames, in twice the time (all 325 in
  // docs/tracker.md: p95 6.2 cm, 11.0 cm before the tracker fitted the exposure's start and
  // end; 3.8 cm without the exposure).
  const EvalResult r = track("scenes/tracking/fast_turns.json", 90);
  REQUIRE(r.summary.frames == 90);
  CHECK(r.summary.position_m.p95 <= 0.10);
  CHECK(r.right_half_share >= 0.98);
  CHECK(r.track_summary.frames_lost == 0);
}
