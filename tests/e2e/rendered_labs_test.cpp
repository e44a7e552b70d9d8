// Rendered labs (sim/lab_scene.hpp): five rooms drawn from seeds 1-5, 40 independent frames
// each, localized three ways: with the room's calibration and a field spec that declares
// where its carpet ends; with the same spec but a calibration 5-10 cm off beyond 3 m (as a
// team's own calibration is, far out); and with a spec that does not declare the edge. A
// right pose is one within 10 cm (the center twin folded in); no pose more than 0.5 m off
// may be accepted.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/lab_scene.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "omnipitch/sim/stress_scene.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

struct Tally {
  int frames = 0, accepted = 0, right = 0, far_off = 0;
  std::map<std::string, int> refusals;
};

void count(const Localization& r, const Pose2& truth, Tally* t) {
  ++t->frames;
  if (!r.estimate.ok) {
    ++t->refusals[poseFailureText(r.estimate.failure)];
    return;
  }
  ++t->accepted;
  const double error_m = scoreFrame(truth, r.estimate.field_from_robot).folded.position_m;
  t->right += error_m <= 0.10;
  t->far_off += error_m > 0.5;
}

// The calibration with its floor distance `sign` x (0 at 3 m, 5 cm at 3.5 m, 10 cm from
// 5 m) off: what a team's table or carpet gives far out.
RadialCalibration offBeyond3m(const RadialCalibration& c, double sign) {
  std::vector<RadialSample> samples;
  for (int i = 0; i <= 400; ++i) {
    const double rho = c.minRadiusPx() + (c.maxRadiusPx() - c.minRadiusPx()) * i / 400;
    const double d = *c.distance(rho);
    const double off = d <= 3.0   ? 0.0
                       : d <= 3.5 ? 0.1 * (d - 3.0)
                                  : 0.05 + 0.05 * std::min(1.0, (d - 3.5) / 1.5);
    samples.push_back({rho, d + sign * off});
  }
  return fitRadialCalibration(samples, c.degree(), c.center()).calibration;
}

// Room `seed` of 40 frames, written to `dir` and read back as a user's scene.
Scene room(std::uint64_t seed, const std::filesystem::path& dir) {
  LabSceneOptions options;
  options.base_scene = test::sourcePath("scenes/lab6x4.json");
  options.frames = 40;
  options.seed = seed;
  const std::string name = "lab" + std::to_string(seed);
  const LabScene lab = makeLabScene(options, dir.string(), name + ".field.json");
  writeFileAtomically((dir / (name + ".field.json")).string(), lab.field.dump(2));
  writeFileAtomically((dir / (name + ".json")).string(), sceneText(lab.scene));
  return loadScene((dir / (name + ".json")).string());
}

std::string refusalsText(const Tally& t) {
  std::string out;
  for (const auto& [why, n] : t.refusals)
    out += (out.empty() ? "" : ", ") + why + " " + std::to_string(n);
  return out.empty() ? "none" : out;
}

}  // namespace

TEST_CASE("rendered labs: right poses in furnished rooms, none far off accepted") {
  const auto dir = test::scratchDir("rendered_labs");
  Tally declared, off, undeclared;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Scene scene = room(seed, dir);
    REQUIRE(scene.trajectory.size() == 40);
    Scene plain = scene;
    plain.field.run_off_edges_m.clear();
    const RadialCalibration calibration = sceneCalibration(scene);
    const Localizer with_edge = sceneLocalizer(scene, calibration);
    const Localizer calibration_off =
        sceneLocalizer(scene, offBeyond3m(calibration, seed % 2 ? 1.0 : -1.0));
    const Localizer without_edge = sceneLocalizer(plain, calibration);
    OmniRenderer renderer(scene);
    for (std::size_t i = 0; i < scene.trajectory.size(); ++i) {
      const Pose2& truth = scene.trajectory[i];
      const cv::Mat image = renderer.render(truth, static_cast<int>(i)).image;
      count(with_edge.localize(image), truth, &declared);
      count(calibration_off.localize(image), truth, &off);
      count(without_edge.localize(image), truth, &undeclared);
    }
  }
  for (const auto& [what, t] : {std::pair{"carpet edge declared", &declared},
                                std::pair{"calibration 5-10 cm off beyond 3 m", &off},
                                std::pair{"carpet edge not declared", &undeclared}}) {
    std::printf(
        "rendered labs, %s: %d frames, %d accepted, %d right (10 cm), %d far off "
        "(0.5 m); refused: %s\n",
        what, t->frames, t->accepted, t->right, t->far_off, refusalsText(*t).c_str());
  }
  CHECK(declared.right >= 0.95 * declared.frames);
  CHECK(declared.far_off == 0);
  CHECK(off.right >= 0.95 * off.frames);
  CHECK(off.far_off == 0);
  CHECK(undeclared.far_off == 0);
}

// Room 1's field is 6 x 4 m, its circle 0.6 m: the circle stage looks for circles of radius
// 0-1.2 m there, and on frames 15 and 21 it found curves of 19 and 22 votes 1.4-1.7 m from
// every arc of the model. The "circle off the field" check refused both right poses; it holds
// only where the window of radii is narrow (kCircleCheckMaxTolerance), and they are posed.
TEST_CASE("rendered labs: a small field's circle window is too wide for the circle check") {
  const Scene scene = room(1, test::scratchDir("rendered_labs_circle"));
  REQUIRE(scene.field.center_circle_radius_m == Approx(0.6));
  const Localizer localizer = sceneLocalizer(scene, sceneCalibration(scene));
  OmniRenderer renderer(scene);
  for (const int i : {15, 21}) {
    INFO("frame " << i);
    const Pose2& truth = scene.trajectory.at(static_cast<std::size_t>(i));
    const Localization r = localizer.localize(renderer.render(truth, i).image);
    REQUIRE(r.estimate.ok);
    CHECK(scoreFrame(truth, r.estimate.field_from_robot).folded.position_m < 0.05);
    CHECK(r.circle.votes >= localizer.options().circle_check_votes);
    CHECK((r.estimate.field_from_robot * r.circle.center_m).norm() > kCircleOnArcM);
  }
}
