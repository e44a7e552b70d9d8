#include "omnipitch/localizer/line_segments.hpp"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace omnipitch;

namespace {
EdgeChains chainsOf(const cv::Mat& edges) { return parseEdgeChains(edges, {}); }

double distanceToSegment(const Eigen::Vector2d& p, const ImageSegment& s) {
  const Eigen::Vector2d ab = s.b_px - s.a_px;
  const double t = std::clamp((p - s.a_px).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (s.a_px + t * ab - p).norm();
}
}  // namespace

TEST_CASE("a polyline chain splits at its corner") {
  cv::Mat edges = cv::Mat::zeros(400, 400, CV_8U);
  cv::line(edges, {50, 50}, {300, 100}, 255, 1, cv::LINE_8);
  cv::line(edges, {300, 100}, {320, 350}, 255, 1, cv::LINE_8);
  const EdgeChains chains = chainsOf(edges);
  const LineSegments segs = segmentChains(chains, {});
  REQUIRE(segs.segments.size() == 2);
  // The shared end point is the corner, within the one-pixel tolerance.
  const Eigen::Vector2d corner(300, 100);
  CHECK(((segs.segments[0].b_px - corner).norm() <= 1.0 ||
         (segs.segments[0].a_px - corner).norm() <= 1.0));
  CHECK(segs.segments[0].last == segs.segments[1].first);
}

TEST_CASE("arcs become short segments that stay within the deviation bound, in chain order") {
  // Tolerances from one pixel up: a digital curve's staircase alone strays ~0.7 px from
  // any chord, so a smaller tolerance cuts it into pixel steps.
  const double tol = GENERATE(1.0, 1.5, 2.0);
  cv::Mat edges = cv::Mat::zeros(500, 500, CV_8U);
  cv::circle(edges, {250, 250}, 180, 255, 1, cv::LINE_8);
  const EdgeChains chains = chainsOf(edges);
  LineSegmentOptions o;
  o.max_deviation_px = tol;
  o.min_length_px = 0;
  const LineSegments segs = segmentChains(chains, o);
  REQUIRE(segs.segments.size() > 8);
  const auto& pts = chains.chains[0].points;
  for (std::size_t k = 0; k < segs.segments.size(); ++k) {
    const ImageSegment& s = segs.segments[k];
    for (int i = s.first; i <= s.last; ++i) {
      CHECK(distanceToSegment(Eigen::Vector2d(pts[std::size_t(i)].x, pts[std::size_t(i)].y), s) <=
            tol + 1e-9);
    }
    if (k > 0) CHECK(segs.segments[k - 1].last == s.first);
  }
  // A chord of a circle of radius r deviating by at most tol spans about sqrt(8 r tol):
  // splitting must not be needlessly fine (pixel steps leave a few short pieces).
  const double chord = std::sqrt(8 * 180 * tol);
  std::vector<double> lengths;
  for (const ImageSegment& s : segs.segments) lengths.push_back((s.b_px - s.a_px).norm());
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  CHECK(lengths[lengths.size() / 2] >= 0.5 * chord);
}

TEST_CASE("segments shorter than the minimum are dropped") {
  cv::Mat edges = cv::Mat::zeros(200, 200, CV_8U);
  cv::line(edges, {20, 20}, {30, 20}, 255, 1, cv::LINE_8);
  cv::line(edges, {20, 100}, {180, 100}, 255, 1, cv::LINE_8);
  LineSegmentOptions o;
  o.min_length_px = 20;
  const LineSegments segs = segmentChains(parseEdgeChains(edges, {5}), o);
  CHECK(segs.segments.size() == 1);
  CHECK(segs.dropped_short == 1);
}
