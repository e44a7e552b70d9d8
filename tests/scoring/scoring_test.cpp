#include "omnipitch/scoring/scoring.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace omnipitch;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST_CASE("heading errors wrap at +-180 degrees") {
  // 179 and -179 degrees are 2 degrees apart, not 358.
  CHECK(poseErrors(Pose2(0, 0, 179 * kDeg), Pose2(0, 0, -179 * kDeg)).heading_deg == Approx(2.0));
  CHECK(poseErrors(Pose2(0, 0, 3 * M_PI), Pose2(0, 0, -M_PI)).heading_deg ==
        Approx(0.0).margin(1e-9));
  CHECK(poseErrors(Pose2(0, 0, 90 * kDeg), Pose2(0, 0, -90 * kDeg)).heading_deg == Approx(180.0));
  CHECK(poseErrors(Pose2(3, 4, 0), Pose2(0, 0, 0)).position_m == Approx(5.0));
}

TEST_CASE("the folded error is the twin's when the twin is nearer the truth") {
  const Pose2 truth(2.0, -1.0, 30 * kDeg);
  // The localizer ranked the mirrored pose first, 3 cm and 1 degree off its twin.
  const Pose2 mirrored = Pose2(2.03, -1.0, 31 * kDeg).centerTwin();
  const FrameScore s = scoreFrame(truth, mirrored);
  REQUIRE(s.ok);
  CHECK(s.twin_nearer);
  CHECK(s.folded.position_m == Approx(0.03));
  CHECK(s.folded.heading_deg == Approx(1.0));
  CHECK(s.absolute.position_m == Approx(std::hypot(4.03, 2.0)));
  CHECK(s.absolute.heading_deg == Approx(179.0));

  const FrameScore direct = scoreFrame(truth, Pose2(2.0, -1.05, 29 * kDeg));
  CHECK_FALSE(direct.twin_nearer);
  CHECK(direct.folded.position_m == Approx(direct.absolute.position_m));
}

TEST_CASE("at the center spot the heading decides between a pose and its twin") {
  const Pose2 truth(0.0, 0.0, 10 * kDeg);
  // 1 cm off, and the pose ranked first is the turned one: both are 1 cm from the truth.
  const FrameScore s = scoreFrame(truth, Pose2(0.01, 0.0, 190 * kDeg));
  CHECK(s.twin_nearer);
  CHECK(s.folded.position_m == Approx(0.01));
  CHECK(s.folded.heading_deg == Approx(0.0).margin(1e-9));
}

TEST_CASE("a frame without a pose is a failure, a wrong pose too") {
  const Pose2 truth(0, 0, 0);
  const std::vector<FrameScore> frames = {
      scoreFrame(truth, Pose2(0.01, 0, 0)),       // right
      scoreFrame(truth, Pose2(0.03, 0, 0)),       // right
      scoreFrame(truth, std::nullopt),            // no pose
      scoreFrame(truth, Pose2(0, 0, 20 * kDeg)),  // wrong heading
  };
  const ScoreSummary s = summarize(frames);
  CHECK(s.frames == 4);
  CHECK(s.with_pose == 3);
  CHECK(s.successes == 2);
  CHECK(s.success_rate == Approx(0.5));
  // Errors cover every pose given, the wrong one included.
  CHECK(s.position_m.count == 3);
  CHECK(s.position_m.median == Approx(0.01));
  CHECK(s.heading_deg.max == Approx(20.0));
  const ScoreSummary none = summarize({scoreFrame(truth, std::nullopt)});
  CHECK(none.success_rate == 0.0);
  CHECK(none.position_m.count == 0);
}
