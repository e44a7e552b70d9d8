// The line hypotheses, the extension that finds a pose without the center circle: the
// field model's own straight lines seen from known poses, so that the truth (or its twin,
// the same view) must be among the hypotheses to within a vote cell.

#include "omnipitch/localizer/line_hypotheses.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "omnipitch/common/error.hpp"
#include "seen_lines.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

const FieldModel& hypothesisTestField() {
  static const FieldModel model(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  return model;
}

// The hypothesis nearest the truth or its twin: position (m) and heading (rad) errors.
std::pair<double, double> nearestHypothesis(const std::vector<Pose2>& hypotheses,
                                            const Pose2& truth) {
  double best_m = INFINITY, best_rad = INFINITY;
  for (const Pose2& h : hypotheses) {
    for (const Pose2& t : {truth, truth.centerTwin()}) {
      const double m = (h.t - t.t).norm();
      if (m < best_m) {
        best_m = m;
        best_rad = std::abs(wrapAngle(h.theta - t.theta));
      }
    }
  }
  return {best_m, best_rad};
}

}  // namespace

TEST_CASE("with the circle hidden, the straight lines alone put the truth among the hypotheses") {
  const LineHypothesisOptions options;
  // A vote cell, and the plateau's middle: the strips agree over 2 match_m.
  const double kWithinM = options.bin_m;
  constexpr double kHeadingRad = 1e-9;  // the heading comes from the principal angle exactly
  const Pose2 truth = GENERATE(Pose2(3.0, 2.0, 0.4), Pose2(-6.5, -4.0, 2.2), Pose2(8.0, 5.5, -1.0),
                               Pose2(-2.0, 6.8, 3.1), Pose2(0.5, -1.0, -2.7));
  INFO("truth " << truth.x() << ", " << truth.y() << ", " << truth.theta);
  const std::vector<HoughSegment> seen =
      test::straightLinesSeenFrom(hypothesisTestField(), truth, 7.0, 2.5);
  REQUIRE(seen.size() > 20);
  const std::vector<Pose2> hypotheses =
      lineHypotheses(seen, test::principalOf(truth), hypothesisTestField(), options);
  // Two headings a quarter turn apart, at most this many peaks each.
  CHECK(hypotheses.size() <= 2 * static_cast<std::size_t>(options.peaks_per_heading));
  const auto [position_m, heading_rad] = nearestHypothesis(hypotheses, truth);
  CHECK(position_m <= kWithinM);
  CHECK(heading_rad <= kHeadingRad);
}

TEST_CASE("no principal angle, no hypotheses, and bad options are errors naming the option") {
  const Pose2 truth(3.0, 2.0, 0.4);
  const std::vector<HoughSegment> seen =
      test::straightLinesSeenFrom(hypothesisTestField(), truth, 7.0, 0.0);
  CHECK(lineHypotheses(seen, PrincipalAngles{}, hypothesisTestField(), {}).empty());
  CHECK(lineHypotheses({}, test::principalOf(truth), hypothesisTestField(), {}).empty());
  LineHypothesisOptions bad;
  bad.bin_m = 0;
  CHECK_THROWS_AS(lineHypotheses(seen, test::principalOf(truth), hypothesisTestField(), bad),
                  InputError);
  CHECK_THROWS_WITH(bad.check(), Catch::Matchers::Contains("bin_m"));
}
