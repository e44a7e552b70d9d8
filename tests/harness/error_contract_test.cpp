// The error contract, entry point by entry point: each public function whose header says
// "Throws" is called with the bad input the header names, and must throw an
// omnipitch::Error of the kind it says (InputError, a SpecError being one) whose message
// names what the header says it names (the file, the field, the value). One table, so that
// a new entry point's documented error is one more row.

#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "omnipitch/calib/calibrate.hpp"
#include "omnipitch/calib/carpet.hpp"
#include "omnipitch/calib/center_fit.hpp"
#include "omnipitch/calib/distance_table.hpp"
#include "omnipitch/calib/ocam.hpp"
#include "omnipitch/calib/refine.hpp"
#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/harness/pose_csv.hpp"
#include "omnipitch/harness/score_estimates.hpp"
#include "omnipitch/harness/sweep.hpp"
#include "omnipitch/harness/track_csv.hpp"
#include "omnipitch/localizer/edge_detector.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "omnipitch/sim/scene.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

struct Contract {
  const char* entry;               // the function, as its header names it
  std::function<void()> call;      // with the bad input the header names
  ErrorKind kind;                  // what the header promises
  std::vector<std::string> names;  // what the message must name
};

std::string writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("every documented Throws: the kind it names and a message that names the input") {
  const std::filesystem::path dir = test::scratchDir("error_contract");
  const std::string missing = (dir / "missing.json").string();
  const std::string not_a_folder = writeText(dir / "plain.txt", "x\n");
  const MirrorSpec mirror_spec = loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json"));
  const OmniCamera camera(mirror_spec);
  const RadialCalibration calib = calibrateCamera(camera).calibration;
  const FieldSpec field = loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json"));
  const ErrorKind input = ErrorKind::kInput;

  const std::vector<Contract> contracts = {
      // common
      {"writeFileAtomically",
       [&] { writeFileAtomically((dir / "no/such/x.txt").string(), "a"); },
       input,
       {"no/such/x.txt"}},
      {"fileDigest", [&] { fileDigest(missing); }, input, {missing}},
      {"OutputFolder", [&] { OutputFolder folder(not_a_folder); }, input, {not_a_folder}},
      {"readCsv (no file)", [&] { readCsv(missing); }, input, {missing}},
      {"readCsv (no header)",
       [&] { readCsv(writeText(dir / "empty.csv", "")); },
       input,
       {"empty.csv"}},
      {"JsonObjectReader::finish",
       [&] {
         const nlohmann::json spec = {{"lenght_m", 1.0}};  // the reader keeps a reference
         JsonObjectReader r(spec, "spec.json");
         r.finish();
       },
       input,
       {"spec.json", "lenght_m"}},
      {"failInvariant",
       [] { failInvariant("a < b", "here.cpp", 7); },
       ErrorKind::kInternal,
       {"a < b", "here.cpp"}},
      // field, mirror
      {"FieldSpec::check",
       [&] {
         FieldSpec f = field;
         f.length_m = -1;
         f.check();
       },
       input,
       {"length_m"}},
      {"MirrorSpec::check",
       [&] {
         MirrorSpec m = mirror_spec;
         m.focal_px = -5;
         m.check();
       },
       input,
       {"focal_px"}},
      {"RadialCalibration::setMinRadiusPx",
       [&] {
         RadialCalibration c = calib;
         c.setMinRadiusPx(-1);
       },
       input,
       {"-1"}},
      {"RadialCalibration::truncated", [&] { calib.truncated(0.0); }, input, {}},
      {"RadialCalibration::setTilt",
       [&] {
         RadialCalibration c = calib;
         c.setTilt(ViewTilt{0.0, 0.0, 0.0});
       },
       input,
       {"height"}},
      {"RadialCalibration::fromJson",
       [&] { RadialCalibration::fromJson({}, "calib.json"); },
       input,
       {"calib.json"}},
      {"fitRadialCalibration",
       [&] {
         fitRadialCalibration({{10, 1.0}, {20, 2.0}}, 8, {0, 0});
       },
       input,
       {"degree"}},
      {"sampleRadialProfile", [&] { sampleRadialProfile(camera, 1e4, 400, 16); }, input, {}},
      {"calibrateCamera", [&] { calibrateCamera(camera, 8, 0.0); }, input, {"0"}},
      // localizer
      {"searchMask",
       [&] {
         searchMask(calib, {1024, 768}, 0.0, -1.0);
       },
       input,
       {"-1"}},
      {"CannyOptions::check",
       [] {
         CannyOptions o;
         o.blur_sigma_px = -1;
         o.check();
       },
       input,
       {"blur_sigma_px"}},
      {"EdgeDetector::detect",
       [] {
         EdgeDetector(CannyOptions{}, cv::Mat(48, 64, CV_8U, cv::Scalar(255)))
             .detect(cv::Mat(10, 10, CV_8U));
       },
       input,
       {"10"}},
      {"makeLocalizer",
       [&] {
         LocalizerSetup setup;
         setup.image_size = {1024, 768};
         setup.mask_path = (dir / "no_mask.png").string();
         makeLocalizer(calib, field, setup);
       },
       input,
       {"no_mask.png"}},
      // calib
      {"RefineOptions::check",
       [] {
         RefineOptions o;
         o.gates_px.clear();
         o.check();
       },
       input,
       {"gates_px"}},
      {"refineCalibration",
       [&] {
         refineCalibration(calib, NearestLineGrid(FieldModel(field)), std::vector<RefineFrame>{});
       },
       input,
       {"no frames"}},
      {"fitRadialCalibrationAndCenter",
       [&] {
         // Distances that grow with the distance from (500, 500), guessed at (0, 0).
         std::vector<PixelSample> samples;
         for (int i = 0; i < 200; ++i) {
           const Eigen::Vector2d p(500 + 100 * std::cos(0.1 * i) * (1 + i % 5),
                                   500 + 100 * std::sin(0.1 * i) * (1 + i % 5));
           samples.push_back({p, 0.01 * (p - Eigen::Vector2d(500, 500)).norm()});
         }
         fitRadialCalibrationAndCenter(samples, 2, {0, 0}, 30.0);
       },
       input,
       {"center"}},
      {"ocamCalibration",
       [] {
         OcamModel m;
         m.pol = {-150, 0, 0.002};
         m.xc = 240, m.yc = 320, m.height = 480, m.width = 640;
         ocamCalibration(m, 0.0);
       },
       input,
       {"height"}},
      {"ringsFromCarpet",
       [] {
         ringsFromCarpet(cv::Mat(400, 400, CV_8U, cv::Scalar(0)), {200, 200}, {1, 2, 3},
                         "carpet.png");
       },
       input,
       {"carpet.png"}},
      {"readDistanceTable",
       [&] {
         readDistanceTable(writeText(dir / "table.txt", "1 2 3\n4 abc 6\n"), Eigen::Vector2d(0, 0),
                           {1, 1}, 0.001, 10.0);
       },
       input,
       {"table.txt", "2"}},
      {"CalibrationFitOptions::check",
       [] {
         CalibrationFitOptions o;
         o.path = "samples.csv";
         o.degree = 0;
         o.check();
       },
       input,
       {"degree"}},
      {"fitCalibration",
       [&] {
         CalibrationFitOptions o;
         o.path = missing;
         fitCalibration(o);
       },
       input,
       {missing}},
      {"compareCalibrations", [&] { compareCalibrations(calib, calib, 0.0); }, input, {"step"}},
      // harness, sim
      {"evaluateScene", [&] { evaluateScene(missing, EvalOptions{}); }, input, {missing}},
      {"readPoseCsv",
       [&] { readPoseCsv(writeText(dir / "poses.csv", "x_m,y_m,theta_deg\n1,2,3\n1,x,3\n")); },
       input,
       {"poses.csv", "3"}},
      {"scoreEstimates",
       [&] {
         ScoreOptions o;
         o.truth_csv = missing;
         o.estimates_csv = missing;
         scoreEstimates(o);
       },
       input,
       {missing}},
      {"readOdometryCsv", [&] { readOdometryCsv(missing, 10); }, input, {missing}},
      {"readSweepStudy",
       [&] { readSweepStudy(writeText(dir / "study.json", "{\"scene\": 3}")); },
       input,
       {"study.json", "scene"}},
      {"loadGltfMesh", [&] { loadGltfMesh(missing); }, input, {missing}},
      {"trajectoryFromWaypoints",
       [] {
         trajectoryFromWaypoints({Pose2(0, 0, 0), Pose2(1e9, 0, 0)}, 1.0, 1.0, 30.0);
       },
       input,
       {}},
  };
  for (const Contract& c : contracts) {
    INFO(c.entry);
    bool threw = false;
    try {
      c.call();
    } catch (const Error& e) {
      threw = true;
      INFO("message: " << e.what());
      CHECK(e.kind() == c.kind);
      for (const std::string& name : c.names) CHECK_THAT(e.what(), Catch::Contains(name));
    }
    CHECK(threw);
  }
}
