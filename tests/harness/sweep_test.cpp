#include "omnipitch/harness/sweep.hpp"

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/version.hpp"
#include "omnipitch/report/plot.hpp"
#include "sweep_compare.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;
using test::withoutTiming;

namespace {

constexpr int kFrames = 16;  // per point: enough for a median, short enough for CI

SweepDefinition sweepOf(const std::string& param) {
  SweepDefinition s;
  s.scene_path = test::sourcePath("scenes/standard.json");
  s.params = {parseSweepParam(param)};
  s.frames = kFrames;
  return s;
}

// Median folded position error per point, in point order; infinite where no frame got a
// pose (the worst error there is).
std::vector<double> medians(const std::vector<SweepPointResult>& points) {
  std::vector<double> m;
  for (const SweepPointResult& p : points) {
    m.push_back(std::isfinite(p.position_median_m) ? p.position_median_m
                                                   : std::numeric_limits<double>::infinity());
    std::printf("  %s: median %.4f m, success %.2f, calibration max error %.4f m\n",
                nlohmann::json(p.values).dump().c_str(), m.back(), p.success_rate,
                p.calibration_max_error_m);
  }
  return m;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("sweep parameters parse and span their range") {
  const SweepParam p = parseSweepParam("mirror.tilt_deg=0:2:5");
  CHECK(p.path == "mirror.tilt_deg");
  const std::vector<double> v = p.values();
  REQUIRE(v.size() == 5);
  CHECK(v.front() == 0.0);
  CHECK(v[2] == Approx(1.0));
  CHECK(v.back() == 2.0);
  CHECK(parseSweepParam("calib.degree=4:4:1").values() == std::vector<double>{4.0});
  CHECK_THROWS_WITH(parseSweepParam("mirror.tilt_deg=0:2"), Contains("PATH=FROM:TO:STEPS"));
  CHECK_THROWS_WITH(parseSweepParam("mirror.tilt_deg=0:x:3"), Contains("'x' is not a number"));
  CHECK_THROWS_WITH(parseSweepParam("mirror.tilt_deg=0:1:2.5"), Contains("whole number"));

  SweepDefinition grid = sweepOf("calib.degree=2:4:3");
  grid.params.push_back(parseSweepParam("mirror.tilt_deg=0:1:2"));
  const std::vector<SweepPoint> points = sweepPoints(grid);
  REQUIRE(points.size() == 6);
  CHECK(points[1].values == std::vector<double>{2.0, 1.0});  // the first varies slowest
  CHECK(points[5].values == std::vector<double>{4.0, 1.0});
}

TEST_CASE("an unknown path or an invalid mirror is an error before any point runs") {
  CHECK_THROWS_WITH(runSweep(sweepOf("mirror.tilt=0:1:2"), 0, 1, nullptr),
                    Contains("mirror.tilt") && Contains("no field 'tilt'"));
  CHECK_THROWS_WITH(runSweep(sweepOf("telescope.zoom=0:1:2"), 0, 1, nullptr),
                    Contains("unknown path") && Contains("assumed.mirror.KEY"));
  // A negative focal length at the range's far end: refused before the first point runs.
  CHECK_THROWS_WITH(runSweep(sweepOf("mirror.focal_px=165:-10:2"), 0, 1, nullptr),
                    Contains("focal_px"));
  CHECK_THROWS_WITH(runSweep(sweepOf("calib.degree=1.5:3:2"), 0, 1, nullptr),
                    Contains("whole degree"));
  // A localizer option out of range at the second point: refused before the first runs
  // (no log line, nothing evaluated).
  int logged = 0;
  CHECK_THROWS_WITH(runSweep(sweepOf("localizer.min_inlier_fraction=0.5:1.5:2"), 0, 1,
                             [&](const std::string&) { ++logged; }),
                    Contains("min_inlier_fraction") && Contains("1.5"));
  CHECK(logged == 0);
  CHECK_THROWS_WITH(runSweep(sweepOf("localizer.fit.inlier_base_m=0:0.1:2"), 0, 1, nullptr),
                    Contains("inlier_base_m"));
}

TEST_CASE("cameras.index picks a camera file; camera.KEY sweeps a camera's keys") {
  SweepDefinition s = sweepOf("cameras.index=0:1:2");
  CHECK_THROWS_WITH(setupPoint(s, sweepPoints(s)[0]), Contains("lists no cameras"));
  s.cameras = {test::sourcePath("scenes/cameras/spherical.json"),
               test::sourcePath("scenes/cameras/conical.json")};
  const PointSetup a = setupPoint(s, sweepPoints(s)[0]), b = setupPoint(s, sweepPoints(s)[1]);
  REQUIRE(a.scene.camera);
  REQUIRE(b.scene.camera);
  CHECK(a.scene.camera->json["profile"]["shape"] == "spherical");
  CHECK(b.scene.camera->json["profile"]["shape"] == "conical");
  CHECK(a.scene_key != b.scene_key);  // different frames: not reused across cameras
  CHECK_FALSE(a.eval.assumed_mirror);
  s.params.push_back(parseSweepParam("mirror.focal_px=160:170:2"));
  CHECK_THROWS_WITH(setupPoint(s, sweepPoints(s)[0]), Contains("does not combine"));

  // A scene whose camera is a profile: its keys, not the mirror's.
  const auto dir = test::scratchDir("sweep_camera_keys");
  nlohmann::json scene = readJsonFile(test::sourcePath("scenes/standard.json"));
  scene.erase("mirror");
  scene["camera"] = test::sourcePath("scenes/cameras/equiangular.json");
  // Written elsewhere: its paths made absolute.
  const auto absolute = [](nlohmann::json& j) {
    j = test::sourcePath("scenes/" + j.get<std::string>());
  };
  absolute(scene["field"]);
  absolute(scene["goal_asset"]);
  absolute(scene["camera_robot"]["body_asset"]);
  for (auto& robot : scene["robots"]) absolute(robot["asset"]);
  const std::string path = (dir / "scene.json").string();
  writeFileAtomically(path, scene.dump());
  SweepDefinition gain = sweepOf("camera.profile.gain=3:4:2");
  gain.scene_path = path;
  const PointSetup g = setupPoint(gain, sweepPoints(gain)[1]);
  CHECK(g.scene.camera->json["profile"]["gain"] == 4.0);
  SweepDefinition mirror = sweepOf("mirror.focal_px=160:170:2");
  mirror.scene_path = path;
  CHECK_THROWS_WITH(setupPoint(mirror, sweepPoints(mirror)[0]),
                    Contains("not a hyperbolic mirror spec") && Contains("camera.KEY"));
}

TEST_CASE("image.width scales the whole image with the same optics") {
  const SweepDefinition s = sweepOf("image.width=640:2048:2");
  const PointSetup small = setupPoint(s, sweepPoints(s)[0]);
  CHECK(small.scene.mirror.width == 640);
  CHECK(small.scene.mirror.height == 480);
  CHECK(small.scene.mirror.focal_px == Approx(165.0 * 640 / 1024));
  CHECK(small.scene.mirror.cx == Approx(319.5));
  CHECK(small.assumed.width == 640);
  const PointSetup big = setupPoint(s, sweepPoints(s)[1]);
  CHECK(big.scene.mirror.height == 1536);
  CHECK(big.scene.mirror.cy == Approx(767.5));
}

// [long]: a sweep runs under the sanitizers in "sweep on the command line...".
TEST_CASE("error falls as the calibration polynomial's degree rises", "[long]") {
  const std::vector<double> m = medians(runSweep(sweepOf("calib.degree=2:6:3"), 0, 1, nullptr));
  // Degree 2 misplaces far floor points by metres; degree 4 by centimetres, degree 6 by
  // millimetres. Allowed: the higher degree may be up to 5 mm worse (noise, 16 frames).
  CHECK(m[1] < m[0]);
  CHECK(m[2] <= m[1] + 0.005);
  CHECK(m[0] > 0.1);
  CHECK(m[2] < 0.05);
}

// [long]: a sweep runs under the sanitizers in "sweep on the command line...".
TEST_CASE("error rises with mirror tilt and with a wrong assumed height", "[long]") {
  const std::vector<double> tilt =
      medians(runSweep(sweepOf("mirror.tilt_deg=0:2:2"), 0, 1, nullptr));
  // 2 degrees of tilt shift the floor by decimetres at a few metres: no radial calibration
  // can model that. At least 2 cm worse (or no pose at all).
  CHECK(tilt[0] < 0.05);
  CHECK(tilt[1] > tilt[0] + 0.02);
  const std::vector<double> height =
      medians(runSweep(sweepOf("assumed.mirror.viewpoint_height_m=0.75:0.77:2"), 0, 1, nullptr));
  // 2 cm too high: floor distances 2.7 % too long, 10 cm at 4 m.
  CHECK(height[1] > height[0] + 0.02);
}

// [long]: shards are merged under the sanitizers in "a failed point is recorded..." and
// "sweep-merge refuses shards...".
TEST_CASE("merging the shards of a sweep gives the whole run, timing aside", "[long]") {
  const std::filesystem::path dir = test::scratchDir("sweep_merge");
  SweepDefinition s = sweepOf("calib.degree=3:6:4");
  s.frames = 4;
  SweepRunOptions run;
  run.out_dir = (dir / "whole").string();
  runSweep(s, run);
  for (int shard = 0; shard < 3; ++shard) {
    run.shard = shard;
    run.shards = 3;
    run.out_dir = (dir / ("shard" + std::to_string(shard))).string();
    runSweep(s, run);
  }
  const std::vector<std::string> shards = {(dir / "shard2").string(), (dir / "shard0").string(),
                                           (dir / "shard1").string()};
  mergeSweeps(shards, (dir / "merged").string());
  const std::string whole = readText((dir / "whole" / "sweep.csv").string());
  const std::string merged = readText((dir / "merged" / "sweep.csv").string());
  CHECK(whole.size() > 100);
  CHECK(withoutTiming(merged) == withoutTiming(whole));
  CHECK(std::filesystem::file_size(dir / "merged" / "sweep.png") > 1000);
  // A shard missing, or one twice: refused.
  CHECK_THROWS_WITH(mergeSweeps({shards[0], shards[1]}, (dir / "bad").string()),
                    Contains("point 1") && Contains("in none"));
  CHECK_THROWS_WITH(
      mergeSweeps({shards[0], shards[0], shards[1], shards[2]}, (dir / "bad").string()),
      Contains("also in"));
  // A shard whose points.json lacks a figure (a renamed key) is refused, naming the key,
  // rather than merged into an empty column.
  const std::filesystem::path renamed = dir / "renamed";
  std::filesystem::copy(dir / "shard1", renamed);
  nlohmann::json ps = readJsonFile((renamed / "points.json").string());
  ps[0]["position_p95"] = ps[0]["position_p95_m"];
  ps[0].erase("position_p95_m");
  std::ofstream((renamed / "points.json").string()) << ps.dump();
  CHECK_THROWS_WITH(mergeSweeps({shards[0], renamed.string(), shards[2]}, (dir / "bad").string()),
                    Contains("points.json") && Contains("no 'position_p95_m'"));
  CHECK_FALSE(std::filesystem::exists(dir / "bad"));
}

TEST_CASE("sweep on the command line writes its table, CSV and plot") {
  const std::filesystem::path dir = test::scratchDir("sweep_cli");
  std::istringstream in;
  std::ostringstream out, err;
  const int code =
      runCli({"sweep", test::sourcePath("scenes/standard.json"), "--param", "calib.degree=4:8:2",
              "--param", "mirror.tilt_deg=0:1:2", "--frames", "2", "--out", dir.string()},
             in, out, err);
  INFO(err.str());
  REQUIRE(code == kExitOk);
  CHECK_THAT(err.str(), Contains("sweep point 4/4"));
  for (const char* f : {"sweep.csv", "sweep.md", "sweep.png", "sweep.json", "points.json"})
    CHECK(std::filesystem::file_size(dir / f) > 100);
  CHECK_THAT(readText((dir / "sweep.md").string()), Contains("| calib.degree | mirror.tilt_deg |"));
  // Usage errors, refused while parsing: a scene without --param, a study with --param,
  // neither, and a shard that is not I/N with 0 <= I < N.
  const std::string scene = test::sourcePath("scenes/standard.json");
  const std::string study = test::sourcePath("scenes/studies/tilt.json");
  const std::string param = "calib.degree=4:8:2";
  const std::string bad_out = (dir / "never").string();
  const std::vector<std::vector<std::string>> usage = {
      {"sweep", scene, "--out", bad_out},
      {"sweep", "--study", study, "--param", param, "--out", bad_out},
      {"sweep", "--out", bad_out},
      {"sweep", scene, "--param", param, "--shard", "1/2x", "--out", bad_out},
      {"sweep", scene, "--param", param, "--shard", "1x/2", "--out", bad_out},
      {"sweep", scene, "--param", param, "--shard", "1/2/3", "--out", bad_out},
      {"sweep", scene, "--param", param, "--shard", "2/2", "--out", bad_out},
  };
  for (const std::vector<std::string>& args : usage) {
    std::ostringstream out2, err2;
    INFO(args.size() << " arguments, the last options: " << args[args.size() - 3]);
    CHECK(runCli(args, in, out2, err2) == kExitUsage);
    CHECK_FALSE(err2.str().empty());
  }
  CHECK_FALSE(std::filesystem::exists(bad_out));
}

TEST_CASE("sweep --study with --frames: the flag overrides the study's frames") {
  // Every shipped study names its frames; --frames used to leave the key unread, which the
  // reader then refused as unknown.
  const std::filesystem::path dir = test::scratchDir("sweep_study_frames");
  const std::string study = (dir / "study.json").string();
  writeFileAtomically(study, nlohmann::json{{"scene", test::sourcePath("scenes/standard.json")},
                                            {"params", {"calib.degree=8:8:1"}},
                                            {"frames", 30}}
                                 .dump());
  std::istringstream in;
  std::ostringstream out, err;
  const int code = runCli(
      {"sweep", "--study", study, "--frames", "1", "--out", (dir / "out").string()}, in, out, err);
  INFO(err.str());
  REQUIRE(code == kExitOk);
  const nlohmann::json written =
      nlohmann::json::parse(readText((dir / "out" / "sweep.json").string()));
  CHECK(written["frames"].get<int>() == 1);
}

TEST_CASE("a tracking sweep sets the tracker's options: a filter that trusts the wheels drifts") {
  SweepDefinition s;
  s.scene_path = test::sourcePath("scenes/tracking/bad_odometry.json");
  // The fit's position sigma as shipped, and 1000 times larger: the lines then barely move
  // the pose, and the wheels' 10 % scale error and drift carry it away.
  s.params = {parseSweepParam("tracker.fit_sigma_m=0.03:30:2")};
  s.frames = 90;
  CHECK_THROWS_WITH(runSweep(s, 0, 1, {}),
                    Contains("tracker.fit_sigma_m: a tracker option; the sweep must track"));
  s.eval.track = true;
  const std::vector<SweepPointResult> points = runSweep(s, 0, 1, {});
  REQUIRE(points.size() == 2);
  const std::vector<double> m = medians(points);
  CHECK(m[0] < 0.1);
  CHECK(m[1] > 2 * m[0]);
  const nlohmann::json definition = sweepJson(s, 0, 1);
  CHECK(definition["inputs"]["track"]["tracker"]["fit_sigma_m"] == 0.03);
  CHECK(definition["inputs"]["track"]["start_half"] == "own");
  s.params = {parseSweepParam("tracker.lost_frames=0:2:3")};
  CHECK_THROWS_WITH(runSweep(s, 0, 1, {}), Contains("'lost_frames' = 0: expected >= 1"));
}

TEST_CASE("a tracking sweep's exposure is the one given, 0 included; else the scene's shutter") {
  SweepDefinition s;
  s.scene_path = test::sourcePath("scenes/tracking/fast_turns.json");  // 10 ms at 30 frames/s
  s.eval.track = true;
  s.params = {parseSweepParam("tracker.exposure_frames=0:0.5:2")};
  const std::vector<SweepPoint> points = sweepPoints(s);
  REQUIRE(points.size() == 2);
  const PointSetup instant = setupPoint(s, points[0]), half = setupPoint(s, points[1]);
  CHECK(trackingOptions(instant.scene, instant.eval).exposure_frames == 0.0);
  CHECK(trackingOptions(half.scene, half.eval).exposure_frames == 0.5);
  s.params = {parseSweepParam("tracker.fit_sigma_m=0.03:0.06:2")};
  const PointSetup other = setupPoint(s, sweepPoints(s)[0]);
  CHECK(trackingOptions(other.scene, other.eval).exposure_frames == Approx(0.3));
}

TEST_CASE("a shard with no points says so, and a point reports its frames as it goes") {
  SweepDefinition s = sweepOf("calib.degree=3:4:2");
  s.frames = 2;
  std::vector<std::string> lines;
  const auto log = [&](const std::string& line) { lines.push_back(line); };
  CHECK(runSweep(s, 3, 4, log).empty());
  REQUIRE(lines.size() == 1);
  CHECK_THAT(lines[0], Contains("shard 3/4 holds none of the 2 points"));
  lines.clear();
  CHECK(runSweep(s, 0, 4, log).size() == 1);
  REQUIRE(lines.size() >= 2);
  CHECK_THAT(lines[0], Contains("warning: 4 shards for 2 points"));
  CHECK_THAT(lines.back(), Contains("sweep point 1/2"));
}

TEST_CASE("frames kept for the same true scene are localized again, not rendered again") {
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  EvalOptions o;
  o.frames = 3;
  o.threads = 0;
  const EvalResult fresh = evaluateScene(scene, o);
  CHECK(fresh.frames_rendered == 3);
  RenderedFrames kept;
  o.reuse = &kept;
  o.scene_key = "standard";
  const EvalResult first = evaluateScene(scene, o);
  CHECK(first.frames_rendered == 3);
  REQUIRE(kept.images.size() == 3);
  const EvalResult again = evaluateScene(scene, o);
  CHECK(again.frames_rendered == 0);
  REQUIRE(again.records.size() == fresh.records.size());
  for (std::size_t k = 0; k < fresh.records.size(); ++k) {
    const FrameRecord &a = fresh.records[k], &b = again.records[k];
    CHECK(a.frame == b.frame);
    CHECK(a.ok == b.ok);
    CHECK(a.circle_visible == b.circle_visible);
    CHECK(a.estimate.t == b.estimate.t);
    CHECK(a.estimate.theta == b.estimate.theta);
    CHECK(a.confidence == b.confidence);
  }
  CHECK(again.gl == fresh.gl);
  // Another key, or other frames: rendered, and kept in place of the old ones.
  o.scene_key = "another scene";
  CHECK(evaluateScene(scene, o).frames_rendered == 3);
  o.frames = 2;
  CHECK(evaluateScene(scene, o).frames_rendered == 2);
  CHECK(kept.images.size() == 2);
}

TEST_CASE("a sweep renders once for points that differ only in what the localizer assumes") {
  const auto reused = [](const std::string& param) {
    SweepDefinition s = sweepOf(param);
    s.frames = 2;
    int count = 0;
    runSweep(s, 0, 1, [&](const std::string& line) {
      count += line.find("the last point's frames") != std::string::npos;
    });
    return count;
  };
  CHECK(reused("assumed.field.scale=0.9:1.1:3") == 2);
  CHECK(reused("localizer.fit.iterations=2:4:2") == 1);
  // The true scene changes: every point renders.
  CHECK(reused("mirror.viewpoint_height_m=0.74:0.76:2") == 0);
  CHECK(reused("scene.seed=1:2:2") == 0);
}

TEST_CASE("a failed point is recorded, the others run, and a merge refuses it unless partial") {
  // A search mask of the scene's 1024 x 768 image: the point at 512 px fails on it (a
  // mask of another size), the point at 1024 px runs.
  const std::filesystem::path dir = test::scratchDir("sweep_failed_point");
  const std::string mask = (dir / "mask.png").string();
  writePng(mask, cv::Mat(768, 1024, CV_8U, cv::Scalar(255)));
  const std::string out = (dir / "out").string();
  std::istringstream in;
  std::ostringstream sout, err;
  const int code = runCli({"sweep", test::sourcePath("scenes/standard.json"), "--param",
                           "image.width=512:1024:2", "--frames", "1", "--mask", mask, "--out", out},
                          in, sout, err);
  INFO(err.str());
  CHECK(code == kExitFailure);
  CHECK_THAT(err.str(), Contains("sweep point 1/2 (image.width = 512) failed") &&
                            Contains("1 of 2 points failed") && Contains("1024x768"));
  const nlohmann::json points = readJsonFile(out + "/points.json");
  REQUIRE(points.size() == 2);
  CHECK_THAT(points[0]["error"].get<std::string>(), Contains("mask"));
  CHECK(points[1]["frames"].get<int>() == 1);
  CHECK_THAT(readText(out + "/sweep.md"), Contains("## Failed points") && Contains("- point 0"));
  // sweep.csv: the header and the point that ran.
  const std::string csv = readText(out + "/sweep.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 2);

  const std::string merged = (dir / "merged").string();
  CHECK_THROWS_WITH(mergeSweeps({out}, merged),
                    Contains("point 0 failed in " + out) && Contains("--allow-partial"));
  CHECK_FALSE(std::filesystem::exists(merged));
  const SweepMergeSummary partial = mergeSweeps({out}, merged, /*allow_partial=*/true);
  CHECK(partial.points == 2);
  CHECK(partial.failed == 1);
  CHECK(partial.missing == 0);
  CHECK_THAT(readText(merged + "/sweep.md"), Contains("## Failed points"));
}

TEST_CASE(
    "a resumed sweep keeps the finished points and runs the rest, and another sweep is refused") {
  const std::filesystem::path dir = test::scratchDir("sweep_resume");
  SweepDefinition s = sweepOf("calib.degree=3:5:3");
  s.frames = 2;
  SweepRunOptions run;
  run.out_dir = (dir / "whole").string();
  runSweep(s, run);
  // A run stopped after its first point: its points.json as it was then.
  const std::filesystem::path cut = dir / "cut";
  std::filesystem::copy(dir / "whole", cut);
  nlohmann::json points = readJsonFile((cut / "points.json").string());
  points.erase(points.begin() + 1, points.end());
  writeFileAtomically((cut / "points.json").string(), points.dump());

  std::vector<std::string> lines;
  run.out_dir = cut.string();
  run.resume = true;
  run.log = [&](const std::string& line) { lines.push_back(line); };
  const std::vector<SweepPointResult> resumed = runSweep(s, run);
  REQUIRE(resumed.size() == 3);
  REQUIRE_FALSE(lines.empty());
  CHECK_THAT(lines.front(), Contains("1 of the shard's 3 points done, 2 to run"));
  // That line and one per point run; a point that runs 10 s or more (a loaded machine,
  // the sanitizers) also logs its progress, which is not counted.
  const auto progress = [](const std::string& line) {
    return line.find(" frames/s") != std::string::npos;
  };
  CHECK(std::count_if(lines.begin(), lines.end(),
                      [&](const std::string& l) { return !progress(l); }) == 3);
  CHECK(resumed[0].wall_s == points[0]["wall_s"].get<double>());  // kept, not run again
  CHECK(withoutTiming(readText((cut / "sweep.csv").string())) ==
        withoutTiming(readText((dir / "whole" / "sweep.csv").string())));

  // The folder of another sweep (other frames) or another shard: refused, nothing changed.
  const std::string kept = readText((cut / "points.json").string());
  SweepDefinition other = s;
  other.frames = 3;
  CHECK_THROWS_WITH(runSweep(other, run),
                    Contains("--resume") && Contains("'frames' is 2 there, 3 in this run"));
  SweepRunOptions shard = run;
  shard.shards = 2;
  CHECK_THROWS_WITH(runSweep(s, shard), Contains("'shard.count' is 1 there, 2 in this run"));
  CHECK(readText((cut / "points.json").string()) == kept);
}

TEST_CASE("sweep-merge refuses shards whose inputs differ, naming the key and both values") {
  const std::filesystem::path dir = test::scratchDir("sweep_merge_inputs");
  // The scene copied where the test may change it, its paths made absolute.
  const std::string scene = (dir / "scene.json").string();
  nlohmann::json scene_json = readJsonFile(test::sourcePath("scenes/standard.json"));
  const std::filesystem::path scenes = test::sourcePath("scenes");
  const auto absolute = [&](nlohmann::json& path) {
    path = (scenes / path.get<std::string>()).string();
  };
  for (const char* key : {"field", "mirror", "goal_asset"}) absolute(scene_json[key]);
  absolute(scene_json["camera_robot"]["body_asset"]);
  for (auto& robot : scene_json["robots"]) absolute(robot["asset"]);
  writeFileAtomically(scene, scene_json.dump(2));

  SweepDefinition s;
  s.scene_path = scene;
  s.params = {parseSweepParam("calib.degree=4:5:2")};
  s.frames = 1;
  SweepRunOptions run;
  run.shards = 2;
  const std::string a = (dir / "a").string(), b = (dir / "b").string();
  run.out_dir = a;
  runSweep(s, run);
  run.shard = 1;
  run.out_dir = b;
  // The same scene typed another way: the same sweep.
  SweepDefinition typed = s;
  typed.scene_path = (dir / "." / ".." / dir.filename() / "scene.json").string();
  const std::vector<SweepPointResult> points_b = runSweep(typed, run);
  CHECK(mergeSweeps({a, b}, (dir / "merged").string()).points == 2);

  // Shard 1's points under a definition that differs in one input.
  const auto refused = [&](const SweepDefinition& variant, const std::string& key) {
    const std::string c = (dir / "c").string();
    std::filesystem::remove_all(c);
    writeSweep(sweepJson(variant, 1, 2), points_b, c);
    const std::string bad = (dir / "bad").string();
    INFO(key);
    CHECK_THROWS_WITH(mergeSweeps({a, c}, bad),
                      Contains("'" + key + "' is ") && Contains(" there, ") && Contains(" here"));
    CHECK_FALSE(std::filesystem::exists(bad));
  };
  SweepDefinition v = s;
  v.frames = 2;
  refused(v, "frames");
  v = s;
  v.eval.seed = 7;
  refused(v, "seed");
  v = s;
  v.eval.localizer.canny.low_threshold = 30;
  refused(v, "inputs.localizer.canny.low_threshold");
  v = s;
  v.eval.localizer.canny.backend = CannyBackend::kOpenCl;
  refused(v, "inputs.localizer.canny.backend");
  v = s;
  v.eval.localizer.near_lines = false;
  refused(v, "inputs.localizer.near_lines");
  v = s;
  v.eval.calib_max_distance_m = 8;
  refused(v, "inputs.calibration.max_distance_m");
  v = s;
  v.eval.gl = glBackendFromEnvironment() == GlBackend::kEgl ? GlBackend::kOsmesa : GlBackend::kEgl;
  refused(v, "inputs.gl");
  v = s;
  v.eval.mask_path = (dir / "mask.png").string();
  writePng(v.eval.mask_path, cv::Mat(768, 1024, CV_8U, cv::Scalar(255)));
  // A mask: the file (its digest) is the first key that differs.
  refused(v, "inputs.files." + std::filesystem::weakly_canonical(v.eval.mask_path).string());
  // The scene's content changed under the same path.
  scene_json["sensor"]["noise_sigma"] = 3.0;
  writeFileAtomically(scene, scene_json.dump(2));
  refused(s, "inputs.files." + std::filesystem::weakly_canonical(scene).string());
  // Another build of the program.
  const std::string c = (dir / "c").string();
  nlohmann::json def = readJsonFile(b + "/sweep.json");
  def["inputs"]["version"] = "0.0.9 (git 000000000000)";
  writeFileAtomically(b + "/sweep.json", def.dump());
  CHECK_THROWS_WITH(mergeSweeps({a, b}, (dir / "bad").string()),
                    Contains("'inputs.version' is \"" + versionText() + "\" there") &&
                        Contains("\"0.0.9 (git 000000000000)\" here"));
}

TEST_CASE("a plot of one absurd value ends and draws no grid it cannot space") {
  // A sweep folder whose parameter is 1e17 (found by fuzzing sweep-merge): 1e17 +- 1 is one
  // double, and the tick loop never moved.
  for (const double v : {1e17, -3e200, 0.0}) {
    Plot plot("one point", "x", "y");
    plot.add({"series", {{v, v}}, plot_colors::kBlue, PlotSeries::Style::kLine, 2});
    const cv::Mat img = plot.render(320, 240);
    CHECK(img.cols == 320);
    CHECK(img.rows == 240);
  }
}

TEST_CASE("a two-parameter sweep's heat maps colour a full success apart from none") {
  // The success map runs from 100 % (the colour map's dark end) down to 0 % (its bright
  // end); a map whose ends were taken in the wrong order painted every cell alike.
  const std::filesystem::path dir = test::scratchDir("sweep_heat_map");
  SweepDefinition s;
  s.scene_path = test::sourcePath("scenes/lab6x4.json");
  s.params = {parseSweepParam("calib.degree=4:5:2"), parseSweepParam("mirror.tilt_deg=0:1:2")};
  std::vector<SweepPointResult> points;
  for (const SweepPoint& p : sweepPoints(s)) {
    SweepPointResult r;
    r.index = p.index;
    r.values = p.values;
    r.frames = 4;
    r.success_rate = p.index % 2 == 0 ? 1.0 : 0.0;
    r.with_pose_rate = 1.0;
    r.position_median_m = p.index % 2 == 0 ? 0.01 : 0.40;
    points.push_back(r);
  }
  writeSweep(sweepJson(s, 0, 1), points, dir.string());
  const cv::Mat png = cv::imread((dir / "sweep.png").string(), cv::IMREAD_COLOR);
  REQUIRE(!png.empty());
  // A cell's corner, away from its text: 2 x 2 cells of 360 x 180 px from (120, 50), the
  // second map below the first (each 50 + 2 * 180 + 60 px high).
  const auto cell = [&](int map, int row, int col) {
    return png.at<cv::Vec3b>(50 + map * 470 + row * 180 + 10, 120 + col * 360 + 340);
  };
  const auto apart = [](const cv::Vec3b& a, const cv::Vec3b& b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
  };
  CHECK(apart(cell(0, 0, 0), cell(0, 0, 1)) > 150);  // 100 % against 0 %
  CHECK(apart(cell(0, 0, 0), cell(0, 1, 0)) < 10);   // 100 % against 100 %
  CHECK(apart(cell(1, 0, 0), cell(1, 0, 1)) > 150);  // 1 cm against 40 cm
}
