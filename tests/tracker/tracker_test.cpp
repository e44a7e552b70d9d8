// The tracker on rendered sequences: the standard path with noisy odometry, a kidnap, and
// the mirrored kidnap that only a heading sensor can reveal. Errors are absolute
// (unfolded): the tracker must name the right half.

#include "omnipitch/tracker/tracker.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

namespace omnipitch {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The standard scene, its renderer and a localizer with the camera's own calibration.
// Each test case holds its own, so the renderer and its GL context end inside the test, as
// in every other test that renders: a renderer kept in a static until exit tears Mesa's
// threads down while LeakSanitizer stops the process for its leak check, and its tracer
// crashed on that (twice in one CI run under the sanitizers, after both tests had passed).
struct Setup {
  Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer renderer{scene};
  Localizer localizer = sceneLocalizer(scene, sceneCalibration(scene));
};

// Odometry from the true motion: a 3 % scale error, 3 mm and 0.1 degrees of noise a frame
// (at 2 m/s and 30 frames/s a frame moves 6.7 cm).
class NoisyOdometry {
 public:
  explicit NoisyOdometry(std::uint64_t seed) : rng_(seed) {}
  Pose2 operator()(const Pose2& before, const Pose2& now) {
    const Pose2 d = before.inverse() * now;
    std::normal_distribution<double> n(0.0, 1.0);
    return Pose2(1.03 * d.x() + 0.003 * n(rng_), 1.03 * d.y() + 0.003 * n(rng_),
                 d.theta + 0.1 * kDeg * n(rng_));
  }

 private:
  std::mt19937_64 rng_;
};

struct Step {
  TrackResult result;
  PoseErrors error{0, 0};
};

// Runs the tracker over `truth` (one pose a frame), the odometry following the poses
// except across `carried_at` (a kidnap: the wheels did not turn).
std::vector<Step> run(Setup& setup, Tracker& tracker, const std::vector<Pose2>& truth,
                      int carried_at = -1, double heading_sigma_rad = 0.0) {
  NoisyOdometry odometry(7);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Step> steps;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const RenderedFrame frame = setup.renderer.render(truth[i], static_cast<int>(i));
    std::optional<Pose2> odo;
    if (i > 0) odo = static_cast<int>(i) == carried_at ? Pose2() : odometry(truth[i - 1], truth[i]);
    std::optional<HeadingReading> heading;
    if (heading_sigma_rad > 0)
      heading = HeadingReading{truth[i].theta + heading_sigma_rad * n(rng), heading_sigma_rad};
    Step s{tracker.track(frame.image, odo, heading)};
    if (s.result.ok) s.error = poseErrors(s.result.field_from_robot, truth[i]);
    steps.push_back(std::move(s));
  }
  return steps;
}

void print(const char* what, const std::vector<Step>& steps) {
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    std::printf("  %s %2zu: %-12s %s error %.3f m %.2f deg%s\n", what, i,
                trackStatusText(s.result.status), s.result.corrected ? "corrected" : "predicted",
                s.error.position_m, s.error.heading_deg, s.result.solved ? " (solved)" : "");
  }
}

}  // namespace

TEST_CASE("tracker options are checked and statuses have stable names") {
  omnipitch::TrackerOptions o;
  CHECK_NOTHROW(o.check());
  o.fit_sigma_m = 0;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("fit_sigma_m"));
  o = {};
  o.lost_frames = 0;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("lost_frames"));
  o = {};
  o.slip_hold_frames = 0;  // a slip lasts its own frame at least
  CHECK_THROWS_WITH(o.check(), Catch::Contains("slip_hold_frames") && Catch::Contains(">= 1"));
  o = {};
  o.slip_rollback_frames = -1;
  CHECK_THROWS_WITH(o.check(), Catch::Contains("slip_rollback_frames"));
  o = {};
  o.exposure_frames = 1.5;  // a shutter open longer than the frame interval
  CHECK_THROWS_WITH(o.check(), Catch::Contains("exposure_frames") && Catch::Contains("0 .. 1"));
  CHECK(std::string(trackStatusText(TrackStatus::kRelocalized)) == "relocalized");
}

// [long]: the tracker runs under the sanitizers in "a robot carried elsewhere...".
TEST_CASE("on the standard path with noisy odometry the tracker keeps the right half", "[long]") {
  Setup setup;
  // The first 2 s of the standard path (from (-9, -5) along the touch line), started on
  // the own half: every frame a pose, unfolded errors p95 within issue 13's gates (5 cm,
  // 0.5 degrees; the single-frame localizer's folded p95 on the demo: 7.1 cm, 0.26
  // degrees) and none beyond 10 cm or 1 degree.
  constexpr double kP95M = 0.05, kP95Deg = 0.5, kMaxM = 0.10, kMaxDeg = 1.0;
  const std::vector<Pose2> truth(setup.scene.trajectory.begin(),
                                 setup.scene.trajectory.begin() + 60);
  Tracker tracker(setup.localizer, TrackerOptions{}, StartHalf::kOwn);
  const std::vector<Step> steps = run(setup, tracker, truth);
  int solved = 0;
  std::vector<double> m, deg;
  for (const Step& s : steps) {
    REQUIRE(s.result.ok);
    m.push_back(s.error.position_m);
    deg.push_back(s.error.heading_deg);
    solved += s.result.solved ? 1 : 0;
  }
  const ErrorStats pm = errorStats(m), pd = errorStats(deg);
  std::printf(
      "tracker, 60 frames: position p95 %.3f m, max %.3f m; heading p95 %.2f deg, max %.2f deg; "
      "the localizer solved %d frames\n",
      pm.p95, pm.max, pd.p95, pd.max, solved);
  if (pm.max > kMaxM || pd.max > kMaxDeg) print("standard", steps);
  CHECK(pm.p95 <= kP95M);
  CHECK(pd.p95 <= kP95Deg);
  CHECK(pm.max <= kMaxM);
  CHECK(pd.max <= kMaxDeg);
  CHECK(solved <= 3);  // the fit at the prediction does the work
}

// [long]: 180 rendered frames (a minute under the sanitizers, which run the tracker in the
// kidnap tests).
TEST_CASE("a robot that never moves sideways learns its x scale and no y scale from the noise",
          "[long]") {
  Setup setup;
  // 12 m straight ahead along +x, facing +x: the wheels report 1.03 times the motion along
  // x, and along y 3 mm of noise a frame and nothing else. The x scale is learned; along y
  // nothing can be (any scale times no motion is no motion), so the estimate must stay at
  // its start: a filter that took the noise for motion learns the scale that shrinks it
  // away (1.05 here before the scale's Jacobian counted only the motion above the noise).
  std::vector<Pose2> truth;
  for (int i = 0; i < 180; ++i) truth.push_back(Pose2(-6.0 + 0.0667 * i, -3.0, 0.0));
  Tracker tracker(setup.localizer, truth.front(), TrackerOptions{});
  const std::vector<Step> steps = run(setup, tracker, truth);
  const Eigen::Vector2d scale = steps.back().result.odometry_scale;
  std::printf("12 m straight ahead: odometry scale x %.4f (true 1.03), y %.4f (no motion)\n",
              scale.x(), scale.y());
  CHECK(std::abs(scale.x() - 1.03) <= 0.01);
  CHECK(std::abs(scale.y() - 1.0) <= 0.01);
  for (const Step& s : steps) CHECK(s.error.position_m <= 0.05);
}

TEST_CASE("a slip does not drag the odometry's calibration", "[long]") {
  Setup setup;
  // 12 m straight ahead along +x, the wheels reporting 1.03 times the motion, and from
  // frame 120 (8 m out) 0.4 times that for 15 frames (the wheels lose their grip: they
  // report less than the robot moved). The x scale is still learning upwards there, toward
  // 1.03 (the test above); the slip drags it down.
  // Two trackers on the same frames: the default slip (it lasts slip_hold_frames, and what the
  // calibration learned just before it was seen is undone) and a slip of its fit's frame
  // alone, with nothing undone.
  std::vector<Pose2> truth;
  for (int i = 0; i < 180; ++i) truth.push_back(Pose2(-6.0 + 0.0667 * i, -3.0, 0.0));
  TrackerOptions brief;
  brief.slip_hold_frames = 1;
  brief.slip_rollback_frames = 0;
  Tracker tracker(setup.localizer, truth.front(), TrackerOptions{});
  Tracker brief_tracker(setup.localizer, truth.front(), brief);
  NoisyOdometry odometry(7);
  constexpr int kSlipFrom = 120, kSlipFrames = 15;
  double before = 0, brief_before = 0, moved = 0, brief_moved = 0, worst_m = 0;
  int slip_frames = 0;
  for (int i = 0; i < static_cast<int>(truth.size()); ++i) {
    const RenderedFrame frame = setup.renderer.render(truth[i], i);
    std::optional<Pose2> odo;
    if (i > 0) {
      odo = odometry(truth[i - 1], truth[i]);
      if (i >= kSlipFrom && i < kSlipFrom + kSlipFrames)
        *odo = Pose2(0.4 * odo->x(), 0.4 * odo->y(), odo->theta);
    }
    const TrackResult r = tracker.track(frame.image, odo);
    const TrackResult b = brief_tracker.track(frame.image, odo);
    REQUIRE(r.ok);
    REQUIRE(b.ok);
    worst_m = std::max(worst_m, poseErrors(r.field_from_robot, truth[i]).position_m);
    if (i == kSlipFrom - 1) {
      before = r.odometry_scale.x();
      brief_before = b.odometry_scale.x();
    }
    if (i >= kSlipFrom) {
      moved = std::max(moved, before - r.odometry_scale.x());
      brief_moved = std::max(brief_moved, brief_before - b.odometry_scale.x());
      slip_frames += r.slipping ? 1 : 0;
    }
  }
  std::printf(
      "a slip x0.4 for 15 frames at 8 m: the x scale %.4f before it (true 1.03), at most %.4f "
      "below that after it (a slip of one frame, nothing undone: %.4f before, %.4f below); %d "
      "slip frames; position error at most %.3f m\n",
      before, moved, brief_before, brief_moved, slip_frames, worst_m);
  CHECK(moved <= 0.002);  // 0.2 % of the scale
  CHECK(moved < brief_moved);
  CHECK(slip_frames >= kSlipFrames);
  CHECK(worst_m <= 0.12);
}

TEST_CASE("a robot carried elsewhere is found again within 10 frames") {
  Setup setup;
  // 20 frames on the path, then carried to (3, 2) facing -60 degrees and left there.
  std::vector<Pose2> truth(setup.scene.trajectory.begin(), setup.scene.trajectory.begin() + 20);
  const Pose2 there(3.0, 2.0, -60 * kDeg);
  for (int i = 0; i < 20; ++i) truth.push_back(there);
  Tracker tracker(setup.localizer, TrackerOptions{}, StartHalf::kOwn);
  // With a heading sensor (5 degrees): the half after the kidnap is decided by it.
  const std::vector<Step> steps = run(setup, tracker, truth, 20, 5 * kDeg);
  int recovered_at = -1;
  for (int i = 20; i < static_cast<int>(steps.size()); ++i) {
    const bool right =
        steps[i].result.ok && steps[i].error.position_m <= 0.1 && steps[i].error.heading_deg <= 1.0;
    if (right && recovered_at < 0) recovered_at = i;
    if (!right) recovered_at = -1;
  }
  if (recovered_at < 0 || recovered_at > 30) print("kidnap", steps);
  std::printf("kidnap at frame 20: right again from frame %d on\n", recovered_at);
  REQUIRE(recovered_at >= 20);
  CHECK(recovered_at - 20 <= 10);
  bool relocalized = false;
  for (const Step& s : steps)
    relocalized = relocalized || s.result.status == TrackStatus::kRelocalized;
  CHECK(relocalized);
  CHECK(steps.back().result.half_known);  // the heading sensor decided it
}

TEST_CASE("after a kidnap without a heading sensor the tracker says the half is unknown") {
  Setup setup;
  std::vector<Pose2> truth(setup.scene.trajectory.begin(), setup.scene.trajectory.begin() + 20);
  for (int i = 0; i < 15; ++i) truth.push_back(Pose2(3.0, 2.0, -60 * kDeg));
  Tracker tracker(setup.localizer, TrackerOptions{}, StartHalf::kOwn);
  const std::vector<Step> steps = run(setup, tracker, truth, 20);
  int restarted = -1;
  for (int i = 0; i < static_cast<int>(steps.size()); ++i) {
    const TrackResult& r = steps[static_cast<std::size_t>(i)].result;
    if (r.status == TrackStatus::kRelocalized && restarted < 0) restarted = i;
    INFO("frame " << i << ": " << trackStatusText(r.status) << ", half probability "
                  << (r.ok ? r.hypotheses.front().probability : 0.0));
    if (restarted < 0) {
      CHECK(r.half_known);  // the start half, kept by continuity
    } else {
      CHECK_FALSE(r.half_known);  // 0.5: the pose and its twin alike
      CHECK(r.hypotheses.front().probability == Approx(0.5));
    }
  }
  CHECK(restarted > 20);
}

// [long]: the tracker runs under the sanitizers in "a robot carried elsewhere...".
TEST_CASE("the mirrored kidnap is seen through the heading sensor alone", "[long]") {
  Setup setup;
  // Carried onto the twin pose: the image is the same; only the heading tells.
  std::vector<Pose2> truth(setup.scene.trajectory.begin(), setup.scene.trajectory.begin() + 20);
  const Pose2 twin = truth.back().centerTwin();
  // How far the pose the tracker held is from the robot once it stands on the twin.
  const double twin_distance_m = (truth.back().t - twin.t).norm();
  REQUIRE(twin_distance_m > 0.5);
  for (int i = 0; i < 15; ++i) truth.push_back(twin);
  for (const double sigma_deg : {5.0, 0.0}) {
    Tracker tracker(setup.localizer, TrackerOptions{}, StartHalf::kOwn);
    const std::vector<Step> steps = run(setup, tracker, truth, 20, sigma_deg * kDeg);
    const PoseErrors last = steps.back().error;
    std::printf("mirrored kidnap, heading sensor %s: last frame %.2f m, %.1f deg off\n",
                sigma_deg > 0 ? "on" : "off", last.position_m, last.heading_deg);
    for (std::size_t i = 25; i < steps.size(); ++i) {
      INFO("frame " << i << ", heading sensor " << (sigma_deg > 0 ? "on" : "off"));
      if (sigma_deg > 0) {
        CHECK(steps[i].error.position_m <= 0.1);
      } else {
        // Without it nothing tells the halves apart: the tracker keeps the pose it had, on
        // the wrong half (or loses it), which is why the sensor alone reveals the kidnap.
        CHECK((!steps[i].result.ok || steps[i].error.position_m >= twin_distance_m - 0.1));
      }
    }
  }
}

}  // namespace omnipitch

TEST_CASE(
    "every tracker option is named once, reads back what is set, whole ones refuse fractions") {
  omnipitch::TrackerOptions o;
  std::set<std::string> names;
  for (const omnipitch::TrackerOptionField& f : omnipitch::trackerOptionFields()) {
    INFO(f.name);
    CHECK(names.insert(f.name).second);
    CHECK_FALSE(f.unit.empty());
    CHECK_FALSE(f.help.empty());
    CHECK((f.real != nullptr) != (f.whole != nullptr));
    const double before = f.get(o);
    f.set(o, before + 2);
    CHECK(f.get(o) == before + 2);
    f.set(o, before);
    CHECK(f.get(o) == before);
    if (f.whole != nullptr)
      CHECK_THROWS_WITH(f.set(o, before + 0.5), Catch::Contains("expected a whole number"));
  }
  CHECK(names.size() == 27);  // every field of TrackerOptions (tracker.cpp asserts its size)
  CHECK_NOTHROW(o.check());
  // The tracker's page lists each as its flag and its sweep path.
  std::ifstream in(omnipitch::test::sourcePath("docs/tracker.md"));
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::string name : names) {
    CHECK_THAT(doc, Catch::Contains("`tracker." + name + "`"));
    std::replace(name.begin(), name.end(), '_', '-');
    CHECK_THAT(doc, Catch::Contains("`--" + name + "`"));
  }
}
