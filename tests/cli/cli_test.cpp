#include "omnipitch/cli/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "omnipitch/calib/bootstrap.hpp"
#include "omnipitch/calib/mirror_image.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/version.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/sim/scene.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::vector<std::string>& args, const std::string& input = "") {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int code = runCli(args, in, out, err);
  return {code, out.str(), err.str()};
}

const std::string kMirror = test::sourcePath("scenes/mirrors/default.json");

}  // namespace

TEST_CASE("mirror info --json carries the contract keys with the model's values") {
  const Result r = run({"mirror", "info", kMirror, "--json"});
  REQUIRE(r.code == kExitOk);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"a_m", "b_m", "viewpoint_height_m", "focal_px", "cx", "cy", "width",
                          "height", "xi", "gamma_px", "horizon_radius_px"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  const OmniCamera cam(loadMirrorSpec(kMirror));
  CHECK(j["xi"].get<double>() == Approx(cam.xi()).epsilon(1e-15));
  CHECK(j["horizon_radius_px"].get<double>() == Approx(cam.horizonRadiusPx()).epsilon(1e-15));
  CHECK(j["ground_resolution"].size() == 6);
  CHECK(j["ground_resolution"][5]["distance_m"].get<double>() == 10.0);
  const auto& bands = j["calibration"]["residual_by_distance"];
  REQUIRE(bands.size() == 6);
  CHECK(bands[5]["to_m"].get<double>() == 10.0);
  // The 4 .. 6 m band is within the centimetre the calibration test holds it to.
  CHECK(bands[3]["max_abs_m"].get<double>() <= 0.01);
}

TEST_CASE("mirror info prints a readable report") {
  const Result r = run({"mirror", "info", kMirror});
  REQUIRE(r.code == kExitOk);
  CHECK_THAT(r.out, Contains("unified model") && Contains("horizon radius") &&
                        Contains("ground resolution") && Contains("max |residual| cm"));
}

TEST_CASE("mirror project and ground answer line by line, none where not seen") {
  const OmniCamera cam(loadMirrorSpec(kMirror));
  const Result p = run({"mirror", "project", kMirror}, "2 0 0\n# comment\n0 0 5\n");
  REQUIRE(p.code == kExitOk);
  std::istringstream lines(p.out);
  double u = 0, v = 0;
  lines >> u >> v;
  const auto expected = cam.floorToPixel({2.0, 0.0});
  REQUIRE(expected);
  CHECK(std::abs(u - expected->x()) < 1e-8);
  CHECK(std::abs(v - expected->y()) < 1e-8);
  CHECK_THAT(p.out, Contains("# comment\nnone\n"));

  std::ostringstream query;
  query.precision(17);
  query << u << " " << v << "\n5000 5000\n";
  const Result g = run({"mirror", "ground", kMirror}, query.str());
  REQUIRE(g.code == kExitOk);
  std::istringstream back(g.out);
  double x = 0, y = 0;
  back >> x >> y;
  CHECK(std::abs(x - 2.0) < 1e-8);
  CHECK(std::abs(y) < 1e-8);
  CHECK_THAT(g.out, Contains("\nnone\n"));
}

TEST_CASE("mirror calibrate writes a calibration the library loads") {
  const std::string path = (test::scratchDir("cli_calibrate") / "calib.json").string();
  const Result r = run({"mirror", "calibrate", kMirror, "--out", path, "--degree", "6"});
  REQUIRE(r.code == kExitOk);
  CHECK_THAT(r.out, Contains("degree 6"));
  CHECK(RadialCalibration::load(path).degree() == 6);
}

TEST_CASE("exit codes: 0 help, 2 usage, 1 failure with one clear message") {
  const Result help = run({"mirror", "info", "--help"});
  CHECK(help.code == kExitOk);
  CHECK_THAT(help.out, Contains("--json"));
  CHECK(run({"--help"}).code == kExitOk);
  const Result version = run({"--version"});
  CHECK(version.code == kExitOk);
  CHECK_THAT(version.out, Contains(versionText()) && Contains("0.1.0 ("));

  CHECK(run({}).code == kExitUsage);
  CHECK(run({"mirror", "frobnicate"}).code == kExitUsage);
  CHECK(run({"mirror", "info"}).code == kExitUsage);  // MIRROR missing
  CHECK(run({"mirror", "info", kMirror, "--degree", "x"}).code == kExitUsage);

  const Result missing = run({"mirror", "info", "/no/such/mirror.json"});
  CHECK(missing.code == kExitFailure);
  CHECK_THAT(missing.err, Contains("/no/such/mirror.json") && Contains("cannot open"));

  const Result bad_line = run({"mirror", "project", kMirror}, "1 2 3\n1 two 3\n");
  CHECK(bad_line.code == kExitFailure);
  CHECK_THAT(bad_line.err, Contains("stdin line 2") && Contains("x y z"));

  // A failed calibrate leaves no file behind: the default mirror sees the floor to 46.5 m.
  const auto dir = test::scratchDir("cli_calibrate_fail");
  const Result far = run(
      {"mirror", "calibrate", kMirror, "--out", (dir / "c.json").string(), "--max-distance", "60"});
  CHECK(far.code == kExitFailure);
  CHECK_FALSE(std::filesystem::exists(dir / "c.json"));
  // Beyond 100 m it is a usage error, before anything is read.
  CHECK(run({"mirror", "calibrate", kMirror, "--out", (dir / "c.json").string(), "--max-distance",
             "5000"})
            .code == kExitUsage);
}

TEST_CASE(
    "an error's kind decides the exit code, and a bug asks for a report, never blaming the input") {
  const auto exitFor = [](std::exception_ptr e) {
    std::ostringstream err;
    const int code = reportError(std::move(e), err);
    return std::make_pair(code, err.str());
  };
  const auto input = exitFor(std::make_exception_ptr(SpecError("f.json: field 'x': expected 1")));
  CHECK(input.first == kExitFailure);
  CHECK(input.second == "omnipitch: f.json: field 'x': expected 1\n");
  const auto fs_refused = exitFor(std::make_exception_ptr(std::filesystem::filesystem_error(
      "cannot create", "/x/y", std::make_error_code(std::errc::permission_denied))));
  CHECK(fs_refused.first == kExitFailure);
  CHECK_THAT(fs_refused.second, Contains("/x/y"));
  const auto usage = exitFor(std::make_exception_ptr(UsageError("--a and --b exclude each other")));
  CHECK(usage.first == kExitUsage);
  CHECK_THAT(usage.second, Contains("--a and --b") && Contains("--help"));
  for (const std::exception_ptr& bug :
       {std::make_exception_ptr(InternalError("a table of 3 rows for 4 frames")),
        std::make_exception_ptr(std::out_of_range("vector::at")), std::make_exception_ptr(42)}) {
    const auto internal = exitFor(bug);
    CHECK(internal.first == kExitInternal);
    CHECK_THAT(internal.second, Contains("internal error") && Contains("please report"));
  }
  // The invariant check names its condition and its place.
  const auto demanded = [] { OMNIPITCH_DEMAND(1 + 1 == 3); };
  CHECK_THROWS_AS(demanded(), InternalError);
  CHECK_THROWS_WITH(demanded(), Contains("1 + 1 == 3") && Contains("cli_test.cpp"));
}

TEST_CASE("render writes frames, masks and truth for exact poses") {
  const auto dir = test::scratchDir("cli_render");
  const auto poses = dir / "poses.csv";
  {
    std::ofstream csv(poses);
    csv << "x_m,y_m,theta_deg\n1.5,-2.0,45\n";
  }
  const Result r = run({"render", test::sourcePath("scenes/standard.json"), "--out",
                        (dir / "out").string(), "--poses", poses.string(), "--pose", "-3,1,-90"});
  REQUIRE(r.code == kExitOk);
  CHECK_THAT(r.err, Contains("2/2 frames"));
  for (const char* f : {"frame_000000.png", "frame_000001.png", "mask_000000.png",
                        "mask_000001.png", "truth.csv"}) {
    INFO(f);
    CHECK(std::filesystem::exists(dir / "out" / f));
  }
  std::ifstream truth(dir / "out" / "truth.csv");
  std::string header, first, second;
  std::getline(truth, header);
  std::getline(truth, first);
  std::getline(truth, second);
  CHECK(header == "frame,x_m,y_m,theta_deg,circle_visible");
  CHECK_THAT(first, Catch::Matchers::StartsWith("0,1.500000,-2.000000,45.000000,"));
  CHECK_THAT(second, Catch::Matchers::StartsWith("1,-3.000000,1.000000,-90.000000,"));
}

TEST_CASE("render --gl egl and --gl osmesa write the same files, and eval records which ran") {
  const auto dir = test::scratchDir("cli_render_gl");
  const std::string scene = test::sourcePath("scenes/standard.json");
  for (const char* gl : {"osmesa", "egl"}) {
    const Result r =
        run({"render", scene, "--out", (dir / gl).string(), "--pose", "1.5,-2,45", "--gl", gl});
    INFO(gl << ": " << r.err);
    REQUIRE(r.code == kExitOk);
  }
  for (const char* f : {"frame_000000.png", "mask_000000.png", "truth.csv"}) {
    INFO(f);
    CHECK(fileDigest((dir / "osmesa" / f).string()) == fileDigest((dir / "egl" / f).string()));
  }
  const Result e = run({"eval", scene, "--out", (dir / "eval").string(), "--frames", "1", "--gl",
                        "egl", "--threads", "0"});
  REQUIRE(e.code == kExitOk);
  const nlohmann::json j = readJsonFile((dir / "eval" / "summary.json").string());
  CHECK_THAT(j["gl"].get<std::string>(), Contains("4.5") && Contains(", egl "));
}

TEST_CASE("render refuses bad poses and frame counts before writing anything") {
  const auto dir = test::scratchDir("cli_render_bad");
  const std::string scene = test::sourcePath("scenes/standard.json");
  const Result pose = run({"render", scene, "--out", (dir / "a").string(), "--pose", "1,2"});
  CHECK(pose.code == kExitFailure);
  CHECK_THAT(pose.err, Contains("--pose") && Contains("X,Y,THETA_DEG"));
  const Result frames =
      run({"render", scene, "--out", (dir / "b").string(), "--pose", "1,2,3", "--frames", "5"});
  CHECK(frames.code == kExitFailure);
  CHECK_THAT(frames.err, Contains("--frames 5") && Contains("only 1 poses"));
  const auto csv = dir / "bad.csv";
  {
    std::ofstream out(csv);
    out << "x_m,y_m,theta_deg\n1,2,3\n4,five,6\n";
  }
  const Result bad_csv =
      run({"render", scene, "--out", (dir / "c").string(), "--poses", csv.string()});
  CHECK(bad_csv.code == kExitFailure);
  CHECK_THAT(bad_csv.err, Contains("bad.csv: line 3"));
  for (const char* sub : {"a", "b", "c"}) CHECK_FALSE(std::filesystem::exists(dir / sub));
}

TEST_CASE("localize finds a rendered frame's pose (or its twin) and reports every stage's time") {
  // One frame near the circle: the paper's method at its best is centimetre-accurate.
  constexpr double kPositionM = 0.10;
  constexpr double kHeadingDeg = 1.0;
  const auto dir = test::scratchDir("cli_localize");
  REQUIRE(run({"render", test::sourcePath("scenes/standard.json"), "--out", dir.string(), "--pose",
               "1.5,-2,40"})
              .code == kExitOk);
  const Result r = run({"localize", "--mirror", kMirror, "--field",
                        test::sourcePath("scenes/fields/msl2023.json"), "--format", "jsonl",
                        (dir / "frame_000000.png").string()});
  REQUIRE(r.code == kExitOk);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j["ok"].get<bool>());
  for (const char* stage : {"canny", "chains", "segments", "rectify", "hough", "principal",
                            "circle", "pose", "lines", "fit"}) {
    CHECK(j[std::string(stage) + "_ms"].is_number());
  }
  // Folded over the center-line symmetry.
  const auto error = [&](const nlohmann::json& p) {
    return std::hypot(p["x_m"].get<double>() - 1.5, p["y_m"].get<double>() + 2.0);
  };
  const nlohmann::json twin = {
      {"x_m", j["twin_x_m"]}, {"y_m", j["twin_y_m"]}, {"theta_deg", j["twin_theta_deg"]}};
  const bool direct = error(j) < error(twin);
  const nlohmann::json& best = direct ? j : twin;
  CHECK(error(best) < kPositionM);
  CHECK(std::abs(std::remainder(best["theta_deg"].get<double>() - 40.0, 360.0)) < kHeadingDeg);

  // The CSV says the same, one named column per value.
  const Result csv =
      run({"localize", "--mirror", kMirror, "--field",
           test::sourcePath("scenes/fields/msl2023.json"), (dir / "frame_000000.png").string()});
  REQUIRE(csv.code == kExitOk);
  std::istringstream lines(csv.out);
  std::string header, row;
  REQUIRE(std::getline(lines, header));
  REQUIRE(std::getline(lines, row));
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::istringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> names = split(header), values = split(row);
  REQUIRE(names.size() == values.size());
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    REQUIRE(it != names.end());
    return std::stod(values[static_cast<std::size_t>(it - names.begin())]);
  };
  CHECK(column("x_m") == Approx(j["x_m"].get<double>()).margin(1e-4));
  CHECK(column("fit_median_m") == Approx(j["fit_median_m"].get<double>()).margin(1e-4));
  CHECK(column("fit_p90_m") == Approx(j["fit_p90_m"].get<double>()).margin(1e-4));
  CHECK(column("fit_within_15cm") == Approx(j["fit_within_15cm"].get<double>()).margin(1e-3));
  // The JSON line's keys are the CSV's columns, no more and no fewer.
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  std::vector<std::string> sorted_names = names;
  std::sort(keys.begin(), keys.end());
  std::sort(sorted_names.begin(), sorted_names.end());
  CHECK(keys == sorted_names);

  // An image path with a comma is one quoted CSV field.
  const std::filesystem::path odd = dir / "frame,one.png";
  std::filesystem::copy_file(dir / "frame_000000.png", odd,
                             std::filesystem::copy_options::overwrite_existing);
  const Result quoted = run({"localize", "--mirror", kMirror, "--field",
                             test::sourcePath("scenes/fields/msl2023.json"), odd.string()});
  REQUIRE(quoted.code == kExitOk);
  CHECK_THAT(quoted.out, Contains("\n\"" + odd.string() + "\",1,"));
}

TEST_CASE("localize and track warn when ten frames' line edges say the calibration is off") {
  const auto dir = test::scratchDir("cli_localize_center");
  REQUIRE(run({"render", test::sourcePath("scenes/standard.json"), "--out", dir.string(),
               "--frames", "12"})
              .code == kExitOk);
  std::vector<std::string> frames;
  for (int i = 0; i < 12; ++i) {
    std::ostringstream name;
    name << "frame_" << std::setw(6) << std::setfill('0') << i << ".png";
    frames.push_back((dir / name.str()).string());
  }
  // The mirror's own calibration, and the same with its center 5 px to the right.
  const RadialCalibration right = calibrateCamera(OmniCamera(loadMirrorSpec(kMirror))).calibration;
  const std::string moved = (dir / "moved.json").string();
  RadialCalibration(right.center() + Eigen::Vector2d(5, 0), right.maxRadiusPx(),
                    right.coefficients())
      .save(moved);
  const auto localize = [&](const std::vector<std::string>& camera) {
    std::vector<std::string> args = {"localize", "--field",
                                     test::sourcePath("scenes/fields/msl2023.json")};
    args.insert(args.end(), camera.begin(), camera.end());
    args.insert(args.end(), frames.begin(), frames.end());
    return run(args);
  };
  const Result fits = localize({"--mirror", kMirror});
  REQUIRE(fits.code == kExitOk);
  CHECK_THAT(fits.err, !Contains("warning"));
  const Result off = localize({"--calib", moved});
  REQUIRE(off.code == kExitOk);
  // The edges move the center back: -5 px along u.
  CHECK_THAT(off.err, Contains("do not fit the calibration") && Contains("(-5.0, ") &&
                          Contains("calib refine"));
  // track checks the lines that corrected its poses, at them.
  std::vector<std::string> track = {"track", "--calib", moved, "--field",
                                    test::sourcePath("scenes/fields/msl2023.json")};
  track.insert(track.end(), frames.begin(), frames.end());
  const Result tracked = run(track);
  REQUIRE(tracked.code == kExitOk);
  CHECK_THAT(tracked.err, Contains("do not fit the calibration") && Contains("(-5.0, "));
}

TEST_CASE("localize --debug-dir draws the field model at the pose over the frame's lines") {
  const auto dir = test::scratchDir("cli_localize_debug");
  REQUIRE(run({"render", test::sourcePath("scenes/standard.json"), "--out", dir.string(), "--pose",
               "1.5,-2,40"})
              .code == kExitOk);
  const Result r = run({"localize", "--mirror", kMirror, "--field",
                        test::sourcePath("scenes/fields/msl2023.json"), "--debug-dir",
                        (dir / "debug").string(), (dir / "frame_000000.png").string()});
  REQUIRE(r.code == kExitOk);
  const cv::Mat omni = cv::imread((dir / "debug" / "frame_000000_omni.png").string());
  REQUIRE(!omni.empty());
  CHECK(!cv::imread((dir / "debug" / "frame_000000_top.png").string()).empty());
  // The model's lines (light blue, 1 px): their pixels lie on the rendered lines, within
  // 3 px (a line's half width and the pose's error).
  cv::Mat model;
  cv::inRange(omni, cv::Scalar(255, 200, 40), cv::Scalar(255, 200, 40), model);
  cv::Mat lines = cv::imread((dir / "mask_000000.png").string(), cv::IMREAD_GRAYSCALE), near;
  cv::dilate(lines, near, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  const int drawn = cv::countNonZero(model);
  CHECK(drawn > 500);
  CHECK(cv::countNonZero(model & near) >= 0.9 * drawn);
}

TEST_CASE("localize refuses contradictory options and unreadable images") {
  const std::string field = test::sourcePath("scenes/fields/msl2023.json");
  const Result both =
      run({"localize", "--mirror", kMirror, "--calib", "c.json", "--field", field, "x.png"});
  CHECK(both.code == kExitUsage);
  CHECK_THAT(both.err, Contains("[--mirror,--calib]"));
  CHECK(run({"localize", "--field", field, "x.png"}).code == kExitUsage);
  CHECK(
      run({"localize", "--mirror", kMirror, "--field", field, "--canny-thresholds", "40", "x.png"})
          .code == kExitUsage);
  const Result image = run({"localize", "--mirror", kMirror, "--field", field, "/no/such.png"});
  CHECK(image.code == kExitFailure);
  CHECK_THAT(image.err, Contains("/no/such.png") && Contains("cannot read"));
  CHECK(run({"localize", "--mirror", kMirror, "--field", field, "--canny", "cuda", "x.png"}).code ==
        kExitUsage);
}

TEST_CASE("track follows rendered consecutive frames on the right half, with odometry") {
  // 12 frames from the start of the standard path (x < 0: the own half), odometry from the
  // truth: every frame a pose within 5 cm and 0.5 degrees, unfolded.
  constexpr double kPositionM = 0.05, kHeadingDeg = 0.5;
  constexpr int kFrames = 12;
  const auto dir = test::scratchDir("cli_track");
  REQUIRE(run({"render", test::sourcePath("scenes/standard.json"), "--out", dir.string(),
               "--frames", std::to_string(kFrames)})
              .code == kExitOk);
  std::vector<Pose2> truth;
  {
    std::ifstream in(dir / "truth.csv");
    std::string line;
    std::getline(in, line);
    for (int i = 0; i < kFrames && std::getline(in, line); ++i) {
      double f, x, y, t;
      char c;
      std::istringstream s(line);
      s >> f >> c >> x >> c >> y >> c >> t;
      truth.emplace_back(x, y, t * M_PI / 180);
    }
  }
  REQUIRE(truth.size() == kFrames);
  const std::string odometry = (dir / "odometry.csv").string();
  {
    std::ofstream out(odometry);
    out << "frame,dx_m,dy_m,dtheta_deg\n0\n";
    for (int i = 1; i < kFrames; ++i) {
      const Pose2 d = truth[i - 1].inverse() * truth[i];
      out << i << "," << d.x() << "," << d.y() << "," << d.theta * 180 / M_PI << "\n";
    }
  }
  std::vector<std::string> args = {"track",
                                   "--mirror",
                                   kMirror,
                                   "--field",
                                   test::sourcePath("scenes/fields/msl2023.json"),
                                   "--odometry",
                                   odometry,
                                   "--format",
                                   "jsonl"};
  for (int i = 0; i < kFrames; ++i) {
    std::ostringstream name;
    name << "frame_" << std::setw(6) << std::setfill('0') << i << ".png";
    args.push_back((dir / name.str()).string());
  }
  const Result r = run(args);
  INFO(r.err);
  REQUIRE(r.code == kExitOk);
  std::istringstream lines(r.out);
  std::string line;
  int i = 0;
  for (; std::getline(lines, line); ++i) {
    const nlohmann::json j = nlohmann::json::parse(line);
    INFO("frame " << i << ": " << line);
    REQUIRE(j["ok"].get<bool>());
    CHECK(j["status"] == "tracking");
    const Pose2 est(j["x_m"].get<double>(), j["y_m"].get<double>(),
                    j["theta_deg"].get<double>() * M_PI / 180);
    CHECK((est.t - truth[i].t).norm() <= kPositionM);
    CHECK(std::abs(wrapAngle(est.theta - truth[i].theta)) * 180 / M_PI <= kHeadingDeg);
    CHECK(j["sigma_x_m"].get<double>() > 0);
    CHECK(j["half_probability"].get<double>() > 0.99);
  }
  CHECK(i == kFrames);

  // Bad sensor files: one error naming the file and the line, nothing printed.
  const auto refused = [&](const std::string& text, const std::string& says) {
    const std::string bad = (dir / "bad.csv").string();
    std::ofstream(bad) << text;
    std::vector<std::string> a = args;
    a[6] = bad;
    const Result b = run(a);
    CHECK(b.code == kExitFailure);
    CHECK_THAT(b.err, Contains("bad.csv") && Contains(says));
    CHECK(b.out.empty());
  };
  refused("frame,dx_m,dy_m,dtheta_deg\n0\n2,0,0,0\n", "frame 2 where frame 1");
  refused("frame,dx_m,dy_m,dtheta_deg\n0\n1,nan,0,0\n", "line 3: column dx_m");
  refused("frame,dx_m,dy_m,dtheta_deg\n0\n1,0,0,0\n", "2 rows for the 12 frames");
  refused("frame,dx,dy,dtheta\n", "expected the header");
  // Contradictory start: a usage error.
  std::vector<std::string> both = args;
  both.insert(both.begin() + 1, {"--initial", "-9,-5,0", "--start-half", "any"});
  CHECK(run(both).code == kExitUsage);
}

TEST_CASE("score reads localize's own output and writes eval's report") {
  const auto dir = test::scratchDir("cli_score");
  REQUIRE(run({"render", test::sourcePath("scenes/standard.json"), "--out", dir.string(), "--pose",
               "1.5,-2,40", "--pose", "-4,3,-100", "--pose", "6,1,170"})
              .code == kExitOk);
  std::vector<std::string> args = {"localize", "--mirror", kMirror, "--field",
                                   test::sourcePath("scenes/fields/msl2023.json")};
  for (int i = 0; i < 3; ++i)
    args.push_back((dir / ("frame_00000" + std::to_string(i) + ".png")).string());
  const Result loc = run(args);
  REQUIRE(loc.code == kExitOk);
  const std::string est = (dir / "localize.csv").string();
  std::ofstream(est) << loc.out;
  const Result folded = run({"score", "--truth", (dir / "truth.csv").string(), "--estimates", est,
                             "--field", test::sourcePath("scenes/fields/msl2023.json"), "--out",
                             (dir / "folded").string(), "--folded"});
  INFO(folded.err);
  REQUIRE(folded.code == kExitOk);
  CHECK_THAT(folded.out, Contains("scored 3 frames (folded): 3 with a pose, success 100.0 %"));
  const nlohmann::json j = readJsonFile((dir / "folded" / "summary.json").string());
  CHECK(j["mode"] == "score");
  CHECK(j["folded"] == true);
  CHECK(j["position_error_m"]["max"].get<double>() < 0.10);
  // The report names the scores' source; the table has a row per frame; the plots are
  // images that draw something.
  CHECK_THAT(readTextFile((dir / "folded" / "report.md").string()),
             Contains("# Scores of") && Contains("3 frames of the truth"));
  const std::string frames_csv = readTextFile((dir / "folded" / "frames.csv").string());
  CHECK(std::count(frames_csv.begin(), frames_csv.end(), '\n') == 4);  // header + 3 frames
  for (const char* f : {"paths.png", "errors.png"}) {
    INFO(f);
    const cv::Mat plot = cv::imread((dir / "folded" / f).string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!plot.empty());
    double lo = 0, hi = 0;
    cv::minMaxLoc(plot, &lo, &hi);
    CHECK(hi - lo > 100);
  }
  // Unfolded, the single-frame localizer names either half: the share is what it is, and
  // every frame is either right or on the twin.
  const Result unfolded =
      run({"score", "--truth", (dir / "truth.csv").string(), "--estimates", est, "--field",
           test::sourcePath("scenes/fields/msl2023.json"), "--out", (dir / "unfolded").string()});
  REQUIRE(unfolded.code == kExitOk);
  const nlohmann::json u = readJsonFile((dir / "unfolded" / "summary.json").string());
  CHECK(u["folded"] == false);
  CHECK(u["success_rate"].get<double>() == Approx(u["right_half_share"].get<double>()));
}

TEST_CASE("eval writes the report files and a summary.json with the contract keys") {
  const std::filesystem::path dir = test::scratchDir("eval");
  const Result r = run({"eval", test::sourcePath("scenes/standard.json"), "--out", dir.string(),
                        "--frames", "3", "--threads", "1"});
  INFO(r.err);
  REQUIRE(r.code == kExitOk);
  CHECK_THAT(r.out, Contains("standard") && Contains("report.md"));
  CHECK_THAT(r.err, Contains("3/3 frames"));
  for (const char* f : {"summary.json", "frames.csv", "report.md", "paths.png", "center.png",
                        "errors.png", "visibility.png"}) {
    INFO(f);
    CHECK(std::filesystem::file_size(dir / f) > 100);
  }
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key :
       {"scene", "frames", "canny_backend", "opencl_device", "gl", "success_rate",
        "position_error_m", "heading_error_deg", "folded", "by_visibility", "timing_ms"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  CHECK(j["frames"] == 3);
  CHECK(j["folded"] == true);
  CHECK(j["canny_backend"] == "cpu");
  for (const char* key : {"render", "canny", "localize"}) CHECK(j["timing_ms"][key] > 0);
  int binned = 0;
  for (const auto& bin : j["by_visibility"]) binned += bin["frames"].get<int>();
  CHECK(binned == 3);
  // One header line and one line per frame.
  std::ifstream csv(dir / "frames.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  CHECK(lines == 4);
}

TEST_CASE("eval refuses a bad scene before it runs any") {
  const std::filesystem::path dir = test::scratchDir("eval_bad");
  const Result r = run({"eval", test::sourcePath("scenes/standard.json"), "/nonexistent/x.json",
                        "--out", (dir / "out").string()});
  CHECK(r.code == kExitFailure);
  CHECK_THAT(r.err, Contains("/nonexistent/x.json"));
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
  CHECK(run({"eval", test::sourcePath("scenes/standard.json"), "--out", dir.string(), "--frames",
             "0"})
            .code == kExitUsage);
  CHECK(run({"eval", test::sourcePath("scenes/standard.json"), "--out", dir.string(), "--canny",
             "gpu"})
            .code == kExitUsage);
}

TEST_CASE("lab-scene writes a loadable lab and its field, the same bytes for the same seed") {
  const std::filesystem::path dir = test::scratchDir("lab_scene");
  const std::string base = test::sourcePath("scenes/lab6x4.json");
  const auto text = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  for (const char* sub : {"one", "two"}) {
    std::filesystem::create_directories(dir / sub);
    const Result r = run({"lab-scene", "--base", base, "--out", (dir / sub / "a.json").string(),
                          "--frames", "30", "--seed", "4"});
    INFO(r.err);
    REQUIRE(r.code == kExitOk);
    CHECK_THAT(r.out, Contains("a.field.json"));
  }
  CHECK(text(dir / "one/a.json") == text(dir / "two/a.json"));
  CHECK(text(dir / "one/a.field.json") == text(dir / "two/a.field.json"));
  const Scene s = loadScene((dir / "one/a.json").string());
  CHECK(s.trajectory.size() == 30);
  // A lab: a small field whose carpet ends within half a metre of its lines, a cross of struts.
  CHECK(s.field.length_m <= 8.0);
  REQUIRE(s.field.run_off_edges_m.size() == 1);
  CHECK(s.field.run_off_edges_m[0] >= 0.1);
  CHECK(s.field.run_off_edges_m[0] <= 0.5);
  CHECK(s.struts.azimuths_rad.size() == 4);
  for (const Pose2& p : s.trajectory) CHECK(withinSurroundings(s.field, p.t));
  const Result other =
      run({"lab-scene", "--base", base, "--out", (dir / "c.json").string(), "--seed", "5"});
  REQUIRE(other.code == kExitOk);
  CHECK(text(dir / "c.field.json") != text(dir / "one/a.field.json"));
  CHECK(run({"lab-scene", "--base", base, "--out", (dir / "d.json").string(), "--frames", "0"})
            .code == kExitUsage);
}

TEST_CASE("stress-scene writes a loadable scene, the same bytes for the same seed") {
  const std::filesystem::path dir = test::scratchDir("stress");
  const std::string base = test::sourcePath("scenes/standard.json");
  for (const char* mode : {"ring", "drive"}) {
    const std::string a = (dir / (std::string(mode) + "_a.json")).string();
    const std::string b = (dir / (std::string(mode) + "_b.json")).string();
    for (const std::string& out : {a, b}) {
      const Result r = run({"stress-scene", "--base", base, "--out", out, "--mode", mode,
                            "--robots", "5", "--frames", "40", "--seed", "3"});
      INFO(r.err);
      REQUIRE(r.code == kExitOk);
    }
    std::ifstream fa(a), fb(b);
    const std::string ta((std::istreambuf_iterator<char>(fa)), {});
    const std::string tb((std::istreambuf_iterator<char>(fb)), {});
    CHECK(ta == tb);
    const Scene s = loadScene(a);
    CHECK(s.trajectory.size() == 40);
    REQUIRE(s.robots.size() == 5);
    for (const PlacedAsset& robot : s.robots) {
      REQUIRE(robot.poses_per_frame.size() == 40);
      for (std::size_t f = 0; f < 40; ++f) {
        // No robot stands on the camera robot.
        CHECK((robot.poses_per_frame[f].t - s.trajectory[f].t).norm() >= 0.9);
      }
    }
  }
  CHECK(run({"stress-scene", "--base", base, "--out", (dir / "x.json").string(), "--robots", "0"})
            .code == kExitUsage);
}

TEST_CASE("a calibration carries its search mask: localize looks only through it") {
  const std::filesystem::path dir = test::scratchDir("cli_calib_mask");
  const std::string field = test::sourcePath("scenes/fields/msl2023.json");
  REQUIRE(run({"render", test::sourcePath("scenes/standard.json"), "--out", dir.string(), "--pose",
               "1.5,-2,40"})
              .code == kExitOk);
  const std::string frame = (dir / "frame_000000.png").string();
  const std::string plain = (dir / "calib.json").string();
  REQUIRE(run({"mirror", "calibrate", kMirror, "--out", plain}).code == kExitOk);
  // A mask that leaves only a pixel's radius about the center: nothing to localize with.
  std::filesystem::create_directories(dir / "masks");
  REQUIRE(run({"calib", "mask", frame, "--center", "512,384", "--radius", "1", "--grow", "0",
               "--out", (dir / "masks" / "blind.png").string()})
              .code == kExitOk);
  nlohmann::json j = readJsonFile(plain);
  j["mask"] = "masks/blind.png";
  const std::string masked = (dir / "masked.json").string();
  std::ofstream(masked) << j.dump(2);

  const auto ok = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"localize", "--field", field, "--format", "jsonl"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.push_back(frame);
    const Result r = run(args);
    REQUIRE(r.code == kExitOk);
    return nlohmann::json::parse(r.out)["ok"].get<bool>();
  };
  CHECK(ok({"--calib", plain}));
  CHECK_FALSE(ok({"--calib", masked}));
  // The same mask given with --mask blinds the plain calibration too.
  CHECK_FALSE(ok({"--calib", plain, "--mask", (dir / "masks" / "blind.png").string()}));

  // A mask of the wrong size is one clear error naming it.
  const std::string small = (dir / "small.png").string();
  REQUIRE(run({"calib", "mask", test::sourcePath("data/real/cnc-lab-2015/log-image-0001.png"),
               "--center", "320,240", "--radius", "200", "--out", small})
              .code == kExitOk);
  const Result wrong =
      run({"localize", "--calib", plain, "--mask", small, "--field", field, frame});
  CHECK(wrong.code == kExitFailure);
  CHECK_THAT(wrong.err, Contains("small.png") && Contains("640x480"));
}

TEST_CASE("calib rim prints and writes the library's mirror image, and refuses one frame") {
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const auto dir = test::scratchDir("cli_calib_rim");
  const std::string json = (dir / "rim.json").string();
  std::vector<std::string> frames;
  for (int i = 1; i <= 4; ++i)
    frames.push_back(real + "log-image-000" + std::to_string(i) + ".png");
  std::vector<std::string> args = {"calib", "rim"};
  args.insert(args.end(), frames.begin(), frames.end());
  args.insert(args.end(), {"--json", json});
  const Result r = run(args);
  REQUIRE(r.code == kExitOk);
  std::vector<cv::Mat> images;
  for (const std::string& f : frames) images.push_back(cv::imread(f, cv::IMREAD_COLOR));
  const MirrorImage m = findMirrorImage(images);
  std::ostringstream expected;
  expected << std::fixed << std::setprecision(2) << "center (" << m.center_px.x() << ", "
           << m.center_px.y() << ") px, rim radius " << m.rim_radius_px << " px";
  CHECK_THAT(r.out, Contains(expected.str()));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
  CHECK(j.at("center_px").at(0).get<double>() == Approx(m.center_px.x()));
  CHECK(j.at("rim_radius_px").get<double>() == Approx(m.rim_radius_px));
  const Result one = run({"calib", "rim", frames.front()});
  CHECK(one.code == kExitFailure);
  CHECK_THAT(one.err, Contains("two frames"));
}

namespace {

// The lab's four frames (three near the center circle, one 2 m off it).
std::vector<std::string> labFrames() {
  std::vector<std::string> frames;
  for (int i = 1; i <= 4; ++i)
    frames.push_back(
        test::sourcePath("data/real/cnc-lab-2015/log-image-000" + std::to_string(i) + ".png"));
  return frames;
}

// `calib bootstrap` on the lab's four frames, their mask and the field, writing
// `dir`/boot.json (and `extra` flags); checks it ran, printed `printed` too ("": nothing
// more), and that the calibration it wrote has the carpet's center within 3 px and its
// floor distances within 6 cm out to 3 m. The carpet's calibration was fitted to the rings
// of a carpet laid around the robot.
RadialCalibration bootstrapLab(const std::filesystem::path& dir,
                               const std::vector<std::string>& extra, const std::string& printed) {
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const std::string out = (dir / "boot.json").string();
  std::vector<std::string> args = {"calib", "bootstrap"};
  for (const std::string& f : labFrames()) args.push_back(f);
  args.insert(args.end(),
              {"--field", ours + "field.json", "--mask", ours + "mask.png", "--out", out});
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = run(args);
  INFO(r.out << r.err);
  REQUIRE(r.code == kExitOk);
  CHECK_THAT(r.out, Contains("wrote " + out) && Contains("center sd") && Contains(printed));
  const RadialCalibration boot = RadialCalibration::load(out);
  const RadialCalibration carpet = RadialCalibration::load(ours + "calib-carpet.json");
  CHECK((boot.center() - carpet.center()).norm() < 3.0);
  for (const double d : {1.0, 1.5, 2.0, 2.5, 3.0}) {
    const double rho = *carpet.radiusAt(d);
    INFO(d << " m");
    CHECK(std::abs(*boot.distance(rho) - d) < 0.06);
  }
  return boot;
}

}  // namespace

// At one degree, the sanitizers' share of the bootstrap (the whole one, at every degree of
// --degree auto, takes minutes under them: the case below). Measured at degree 8: centers
// 0.7 px apart, floor distances within 1.7 cm to 2.1 m and 4.5 cm at 3.4 m of the carpet's.
TEST_CASE(
    "calib bootstrap at one degree calibrates the lab's frames, draws them, refuses too "
    "few") {
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const auto dir = test::scratchDir("cli_calib_bootstrap_one_degree");
  bootstrapLab(dir, {"--degree", "8", "--overlays", (dir / "overlays").string()}, "");
  for (int i = 1; i <= 4; ++i) {
    for (const char* kind : {"_omni.png", "_top.png"}) {
      const std::filesystem::path picture =
          dir / "overlays" / ("log-image-000" + std::to_string(i) + kind);
      INFO(picture);
      CHECK(!cv::imread(picture.string()).empty());
    }
  }
  const std::vector<std::string> frames = labFrames();
  const std::string two = (dir / "two.json").string();
  const Result few = run(
      {"calib", "bootstrap", frames[0], frames[1], "--field", ours + "field.json", "--out", two});
  CHECK(few.code == kExitFailure);
  CHECK_THAT(few.err, Contains("3 frames or more"));
  CHECK_FALSE(std::filesystem::exists(two));
  const Result heights = run({"calib", "bootstrap", frames[0], frames[1], frames[2], "--field",
                              ours + "field.json", "--out", two, "--heights", "1.2,0.4"});
  CHECK(heights.code == kExitUsage);
  CHECK_THAT(heights.err, Contains("--heights") && Contains("0 < LO < HI"));
  CHECK_FALSE(std::filesystem::exists(two));
  const Result degree = run({"calib", "bootstrap", frames[0], frames[1], frames[2], "--field",
                             ours + "field.json", "--out", two, "--degree", "7.5"});
  CHECK(degree.code == kExitUsage);
  CHECK_THAT(degree.err, Contains("--degree") && Contains("auto or a whole number 2 .. 12"));
  CHECK_FALSE(std::filesystem::exists(two));
}

// [long]: the bootstrap runs under the sanitizers in "calib bootstrap at one degree...".
TEST_CASE("calib bootstrap calibrates the lab's frames without their calibration", "[long]") {
  // The lab's frames, their mask, the field: no calibration. Measured: centers 0.7 px
  // apart, the four poses within 1.0-3.4 cm of the carpet's (the goal: 5 cm),
  // floor distances within 1.7 cm out to 2.1 m, 4.4 cm at 2.6 m and 4.5 cm at 3.3 m of the
  // carpet's (the goal: 3 cm out to 3 m, not met beyond 2.5 m; the carpet's and the team's
  // table differ by up to 3.9 cm there).
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const auto dir = test::scratchDir("cli_calib_bootstrap");
  const std::vector<std::string> frames = labFrames();
  const RadialCalibration boot = bootstrapLab(dir, {}, "<- kept");  // the degrees tried
  const RadialCalibration carpet = RadialCalibration::load(ours + "calib-carpet.json");
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(dir / "boot.report.json"));
  CHECK(report.at("refusal").get<std::string>().empty());
  // --degree auto (the default): the bootstrap at each degree, a higher one kept only where
  // it gains significantly over the one kept before it; the report says so, degree by degree.
  const nlohmann::json& degrees = report.at("degrees");
  REQUIRE(degrees.size() == std::size(kAutoDegrees));
  int kept = degrees.front().at("degree").get<int>();
  for (std::size_t k = 1; k < degrees.size(); ++k) {
    const nlohmann::json& t = degrees[k];
    CHECK(t.at("against").get<int>() == kept);
    if (t.at("refusal").get<std::string>().empty() &&
        t.at("gain").get<double>() > kDegreeGainSe * t.at("gain_se").get<double>())
      kept = t.at("degree").get<int>();
  }
  CHECK(boot.degree() == kept);
  const FieldSpec field = loadFieldSpec(ours + "field.json");
  LocalizerSetup setup;
  setup.image_size = {640, 480};
  const Localizer reference = makeLocalizer(carpet, field, setup);
  for (const nlohmann::json& f : report.at("frames")) {
    const std::string name = f.at("frame").get<std::string>();
    INFO(name);
    REQUIRE(f.at("posed").get<bool>());
    const Localization l = reference.localize(cv::imread(name, cv::IMREAD_COLOR));
    REQUIRE(l.estimate.ok);
    const Pose2 p(f.at("x_m").get<double>(), f.at("y_m").get<double>(), 0.0);
    const Pose2& q = l.estimate.field_from_robot;
    CHECK(std::min((p.t - q.t).norm(), (p.t + q.t).norm()) < 0.05);  // the center twin: -t
  }

  // The calibration carries how well it is known by distance (the refits without each
  // pose), and the localizer's checks expect that much: without it, the frame 2 m off the
  // center is refused (poor model fit); with it, a wrong field is still refused on every
  // frame, at a third of its size to 1.4 times it.
  REQUIRE(boot.floorSd().size() >= 4);
  RadialCalibration exact = boot;
  exact.setFloorSd({});
  const cv::Mat far = cv::imread(frames[0], cv::IMREAD_COLOR);
  CHECK(makeLocalizer(boot, field, setup).localize(far).estimate.ok);
  CHECK_FALSE(makeLocalizer(exact, field, setup).localize(far).estimate.ok);
  for (const double k : {0.35, 0.5, 0.7, 1.4}) {
    FieldSpec wrong = field;
    for (double* m : {&wrong.length_m, &wrong.width_m, &wrong.center_circle_radius_m,
                      &wrong.corner_arc_radius_m, &wrong.penalty_mark_distance_m,
                      &wrong.penalty_area.width_m, &wrong.penalty_area.depth_m,
                      &wrong.goal_area.width_m, &wrong.goal_area.depth_m, &wrong.goal.width_m})
      *m *= k;
    const Localizer wrong_field = makeLocalizer(boot, wrong, setup);
    for (const std::string& f : frames) {
      INFO(k << " x the field: " << f);
      CHECK_FALSE(wrong_field.localize(cv::imread(f, cv::IMREAD_COLOR)).estimate.ok);
    }
  }
}

TEST_CASE("calib fit and compare write and print what the library computed") {
  // The fits themselves are tested on their report (tests/calib/calibrate_test.cpp); here,
  // that the commands pass the options, write the file and print the report.
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const auto dir = test::scratchDir("cli_calib_fit");
  const std::string carpet = (dir / "carpet.json").string(), other = (dir / "other.json").string();
  const Result c = run({"calib", "fit", "--carpet", real + "CarpetCalibImage-nase.png", "--rings",
                        "1,1.5,2,2.5,3,4", "--center", "322,235", "--fit-center", "--degree", "4",
                        "--out", carpet});
  REQUIRE(c.code == kExitOk);
  CHECK_THAT(c.out, Contains("rings found at radii") && Contains("center: fitted") &&
                        Contains("residual at each ring") && Contains("4.00 m at"));
  const RadialCalibration a = RadialCalibration::load(carpet);
  CHECK(a.degree() == 4);
  CHECK(std::abs(a.center().y() - 233.3) < 0.5);  // fitted: 1.7 px above --center
  CHECK_FALSE(a.imageSize());  // the carpet image is a crop: the frames' size is not known
  REQUIRE(run({"calib", "fit", "--carpet", real + "CarpetCalibImage-nase.png", "--rings",
               "1,1.5,2,2.5,3,4", "--center", "322,235", "--degree", "3", "--image-size", "640x480",
               "--out", other})
              .code == kExitOk);
  REQUIRE(RadialCalibration::load(other).imageSize());
  CHECK(*RadialCalibration::load(other).imageSize() == Eigen::Vector2i(640, 480));

  const Result cmp = run({"calib", "compare", carpet, other, "--step", "5"});
  REQUIRE(cmp.code == kExitOk);
  CHECK_THAT(cmp.out, Contains("radius_px,a_m,b_m,b_minus_a_cm") && Contains("both hold from"));

  const Result samples = run({"calib", "fit", "--samples", "s.csv", "--center", "1,1",
                              "--fit-center", "--out", (dir / "x.json").string()});
  CHECK(samples.code == kExitUsage);
  CHECK_THAT(samples.err, Contains("--fit-center excludes --samples"));
  // Usage errors, before anything is read: two sources, a carpet without rings, a bad pixel.
  const std::string out = (dir / "y.json").string();
  CHECK(run({"calib", "fit", "--samples", "s.csv", "--table", "t.txt", "--center", "1,1", "--out",
             out})
            .code == kExitUsage);
  CHECK(run({"calib", "fit", "--carpet", "c.png", "--center", "1,1", "--out", out}).code ==
        kExitUsage);
  CHECK(run({"calib", "fit", "--samples", "s.csv", "--center", "1;1", "--out", out}).code ==
        kExitUsage);
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("calib refine: the lab's frames bring a calibration 10 px off back to the carpet's") {
  // The carpet calibration with its center moved (+8, -6) px: on the lab's four frames the
  // refit moves it back to within 1.5 px of the carpet's own center and puts the line
  // edges nearer the field's lines; the report holds every frame.
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const auto dir = test::scratchDir("cli_calib_refine");
  const RadialCalibration carpet = RadialCalibration::load(ours + "calib-carpet.json");
  RadialCalibration off(carpet.center() + Eigen::Vector2d(8, -6), carpet.maxRadiusPx(),
                        carpet.coefficients());
  off.setMinRadiusPx(carpet.minRadiusPx());
  off.setMaskPath(carpet.maskPath());
  const std::string start = (dir / "off.json").string(), out = (dir / "refined.json").string();
  off.save(start);
  std::vector<std::string> args = {"calib", "refine"};
  for (const char* f : {"0001", "0002", "0003", "0004"})
    args.push_back(real + "log-image-" + f + ".png");
  for (const std::string& a : {std::string("--field"), ours + "field.json", std::string("--calib"),
                               start, std::string("--out"), out})
    args.push_back(a);
  const Result r = run(args);
  INFO(r.err);
  REQUIRE(r.code == kExitOk);
  CHECK_THAT(r.out, Contains("center") && Contains("per frame") && Contains("wrote"));
  const RadialCalibration refined = RadialCalibration::load(out);
  CHECK((refined.center() - carpet.center()).norm() < 1.5);
  REQUIRE(refined.imageSize());  // the frames'
  CHECK(*refined.imageSize() == Eigen::Vector2i(640, 480));
  CHECK(std::filesystem::equivalent(refined.maskPath(), carpet.maskPath()));
  const nlohmann::json report =
      nlohmann::json::parse(std::ifstream((dir / "refined.report.json").string()));
  CHECK(report["frames"].size() == 4);
  CHECK(report["after"]["median_m"].get<double>() < report["before"]["median_m"].get<double>());

  // Usage errors, before anything is read or written.
  const std::string never = (dir / "never.json").string();
  CHECK(run({"calib", "refine", real + "log-image-0001.png", "--field", ours + "field.json",
             "--calib", start, "--out", never, "--fit", "center,skew"})
            .code == kExitUsage);
  CHECK(run({"calib", "refine", real + "log-image-0001.png", "--calib", start, "--out", never})
            .code == kExitUsage);
  // A tilt needs the viewpoint's height, which this calibration does not carry.
  const Result tilt = run({"calib", "refine", real + "log-image-0001.png", "--field",
                           ours + "field.json", "--calib", start, "--out", never, "--fit", "tilt"});
  CHECK(tilt.code == kExitFailure);
  CHECK_THAT(tilt.err, Contains("height"));
  CHECK_FALSE(std::filesystem::exists(never));
  const Result twice =
      run({"calib", "refine", real + "log-image-0001.png", "--field", ours + "field.json",
           "--calib", start, "--out", never, "--report", never});
  CHECK(twice.code == kExitFailure);
  CHECK_THAT(twice.err, Contains("the same file"));
  CHECK_FALSE(std::filesystem::exists(never));
  // The four frames stand at four distinct poses and say how far the result may be off;
  // one frame fixes no center apart from its pose: nothing written.
  CHECK_THAT(r.out, Contains("4 distinct pose(s)") && Contains("center sd"));
  CHECK(report["uncertainty"]["poses"].get<int>() == 4);
  const Result one = run({"calib", "refine", real + "log-image-0001.png", "--field",
                          ours + "field.json", "--calib", start, "--out", never});
  CHECK(one.code == kExitFailure);
  CHECK_THAT(one.err, Contains("1 distinct pose") && Contains("nothing written"));
  CHECK_FALSE(std::filesystem::exists(never));
}

// Evidence the localizer refuses does not refit a calibration: a frame of noise (its pose
// refused, poor model fit, at every round) and the lab's frames on another field's spec.
TEST_CASE("calib refine: frames whose poses are refused leave the calibration as it was") {
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const auto dir = test::scratchDir("cli_calib_refine_refused");
  cv::Mat noise(480, 640, CV_8UC3);
  cv::theRNG().state = 7;
  cv::randu(noise, 0, 255);
  const std::string noise_png = (dir / "noise.png").string();
  cv::imwrite(noise_png, noise);
  const std::string never = (dir / "never.json").string();
  const Result r = run({"calib", "refine", noise_png, "--field", ours + "field.json", "--calib",
                        ours + "calib-carpet.json", "--out", never});
  CHECK(r.code == kExitFailure);
  CHECK_THAT(r.err, Contains("no frame gives an accepted pose") &&
                        Contains("noise.png: its pose refused (poor model fit)"));
  CHECK_FALSE(std::filesystem::exists(never));
  std::vector<std::string> args = {"calib", "refine"};
  for (const char* f : {"0001", "0002", "0003", "0004"})
    args.push_back(real + "log-image-" + f + ".png");
  for (const std::string& a :
       {std::string("--field"), test::sourcePath("scenes/fields/msl2023.json"),
        std::string("--calib"), ours + "calib-carpet.json", std::string("--out"), never})
    args.push_back(a);
  const Result other = run(args);
  CHECK(other.code == kExitFailure);
  CHECK_THAT(other.err, Contains("too little evidence"));
  CHECK_FALSE(std::filesystem::exists(never));
}
