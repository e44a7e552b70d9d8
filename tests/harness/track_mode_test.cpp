// The harness's track mode on a short run: frames in order through the tracker, the
// scene's sensors, scored unfolded, with the kidnap found in the summary and the report.
// (The long runs that gate accuracy are tests/e2e/tracking_gates_test.cpp.)

#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/harness/eval_report.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

// [long]: track mode runs under the sanitizers in the CLI's "track follows rendered
// consecutive frames...".
TEST_CASE("track mode: consecutive frames, unfolded scores, the kidnap and its recovery",
          "[long]") {
  EvalOptions o;
  o.track = true;
  o.frames = 75;  // the kidnap of scenes/tracking/kidnaps.json is at frame 60
  const Scene scene = loadScene(test::sourcePath("scenes/tracking/kidnaps.json"));
  const EvalResult r = evaluateScene(scene, o);
  REQUIRE(r.records.size() == 75);
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    CHECK(r.records[i].frame == static_cast<int>(i));
    CHECK(r.records[i].status.has_value());
  }
  CHECK(r.track);
  CHECK(r.unfolded);
  // Unfolded: the summary's worst error is the estimate's own, not the nearer of the pair.
  double worst = 0;
  for (const FrameRecord& f : r.records)
    if (f.ok) worst = std::max(worst, f.score.absolute.position_m);
  CHECK(r.summary.position_m.max == Approx(worst));
  REQUIRE(r.track_summary.kidnaps.size() == 1);
  CHECK(r.track_summary.kidnaps[0].frame == 60);
  CHECK(r.track_summary.kidnaps[0].frames_to_recovery >= 0);
  CHECK(r.track_summary.kidnaps[0].frames_to_recovery <= 10);
  CHECK(r.track_summary.relocalizations >= 1);

  // What `eval --track` prints: the half and the kidnap's recovery beside the table.
  CHECK_THAT(
      summaryTable({r}),
      Contains("on the right half in") &&
          Contains("kidnap at frame 60 onto another pose: right again "
                   "after " +
                   std::to_string(r.track_summary.kidnaps[0].frames_to_recovery) + " frames"));
  const nlohmann::json j = summaryJson(r);
  CHECK(j["mode"] == "track");
  CHECK(j["folded"] == false);
  CHECK(j["track"]["kidnaps"][0]["frame"] == 60);
  CHECK(j["track"].contains("right_half_share_after_1s"));
  const auto dir = test::scratchDir("track_mode");
  writeEvalReport(r, scene.field, dir.string());
  // The files hold this run: the summary and the table as the library makes them, the
  // report's kidnap row, and a track plot of its size that draws something.
  CHECK(readJsonFile((dir / "summary.json").string()) == j);
  CHECK(readTextFile((dir / "frames.csv").string()) == framesCsv(r));
  const std::string report = readTextFile((dir / "report.md").string());
  CHECK_THAT(report, Contains("| kidnap at frame | onto | frames to recovery |") &&
                         Contains("| 60 | ") && Contains("![track](track.png)"));
  const cv::Mat plot = cv::imread((dir / "track.png").string(), cv::IMREAD_COLOR);
  REQUIRE(!plot.empty());
  CHECK(plot.cols == 1100);
  CHECK(plot.rows == 420);
  cv::Mat grey;
  cv::cvtColor(plot, grey, cv::COLOR_BGR2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  CHECK(hi - lo > 100);  // axes and points on the background, not a blank image
}
