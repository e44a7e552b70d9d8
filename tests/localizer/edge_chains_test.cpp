#include "omnipitch/localizer/edge_chains.hpp"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "omnipitch/common/error.hpp"

using namespace omnipitch;

namespace {
bool adjacent(const cv::Point& a, const cv::Point& b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)) == 1;
}
void checkOrdered(const EdgeChain& c, const cv::Mat& edges) {
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    CHECK(edges.at<std::uint8_t>(c.points[i]) != 0);
    if (i > 0) CHECK(adjacent(c.points[i - 1], c.points[i]));
  }
}
}  // namespace

TEST_CASE("an open polyline becomes one chain from end to end") {
  cv::Mat edges = cv::Mat::zeros(400, 400, CV_8U);
  cv::line(edges, {100, 100}, {300, 150}, 255, 1, cv::LINE_8);
  cv::line(edges, {300, 150}, {300, 320}, 255, 1, cv::LINE_8);
  const EdgeChains chains = parseEdgeChains(edges, {});
  REQUIRE(chains.chains.size() == 1);
  const EdgeChain& c = chains.chains[0];
  CHECK_FALSE(c.closed);
  CHECK(static_cast<int>(c.points.size()) == cv::countNonZero(edges));
  checkOrdered(c, edges);
  // It runs from one end of the polyline to the other.
  const cv::Point ends[2] = {c.points.front(), c.points.back()};
  CHECK(((ends[0] == cv::Point(100, 100) && ends[1] == cv::Point(300, 320)) ||
         (ends[1] == cv::Point(100, 100) && ends[0] == cv::Point(300, 320))));
}

TEST_CASE("a circle becomes one closed chain") {
  cv::Mat edges = cv::Mat::zeros(400, 400, CV_8U);
  cv::circle(edges, {200, 200}, 120, 255, 1, cv::LINE_8);
  const EdgeChains chains = parseEdgeChains(edges, {});
  REQUIRE(chains.chains.size() == 1);
  CHECK(chains.chains[0].closed);
  CHECK(static_cast<int>(chains.chains[0].points.size()) == cv::countNonZero(edges));
  checkOrdered(chains.chains[0], edges);
}

TEST_CASE("speckles shorter than the minimum are dropped and counted") {
  cv::Mat edges = cv::Mat::zeros(100, 100, CV_8U);
  cv::line(edges, {10, 10}, {14, 10}, 255, 1, cv::LINE_8);  // 5 pixels
  cv::line(edges, {10, 50}, {80, 50}, 255, 1, cv::LINE_8);  // 71 pixels
  const EdgeChains chains = parseEdgeChains(edges, {10});
  CHECK(chains.chains.size() == 1);
  CHECK(chains.dropped_short == 1);
  REQUIRE_THROWS_AS(parseEdgeChains(edges, {1}), InputError);
}

TEST_CASE("a T junction splits into chains that together cover every pixel once") {
  cv::Mat edges = cv::Mat::zeros(200, 200, CV_8U);
  cv::line(edges, {20, 100}, {180, 100}, 255, 1, cv::LINE_8);
  cv::line(edges, {100, 101}, {100, 180}, 255, 1, cv::LINE_8);
  const EdgeChains chains = parseEdgeChains(edges, {2});
  CHECK(chains.chains.size() >= 2);
  std::size_t total = 0;
  for (const EdgeChain& c : chains.chains) {
    checkOrdered(c, edges);
    total += c.points.size();
  }
  CHECK(static_cast<int>(total) == cv::countNonZero(edges));
}

TEST_CASE("edges on the image's border and in a view into a larger image are traced like any") {
  cv::Mat big = cv::Mat::zeros(140, 260, CV_8U);
  // A view whose rows are not contiguous, 203 px wide: no multiple of the scan's 32.
  cv::Mat edges = big(cv::Rect(17, 9, 203, 97));
  cv::rectangle(edges, {0, 0}, {202, 96}, 255, 1, cv::LINE_8);  // along the view's border
  cv::line(edges, {5, 50}, {195, 60}, 255, 1, cv::LINE_8);
  big.at<std::uint8_t>(8, 30) = 255;  // just above the view: not one of its pixels
  const EdgeChains chains = parseEdgeChains(edges, {2});
  REQUIRE(chains.chains.size() == 2);
  CHECK(chains.dropped_short == 0);
  // Every edge pixel of the view in exactly one chain.
  cv::Mat seen = cv::Mat::zeros(edges.size(), CV_8U);
  int points = 0;
  for (const EdgeChain& c : chains.chains) {
    checkOrdered(c, edges);
    for (const cv::Point& p : c.points) {
      CHECK(seen.at<std::uint8_t>(p) == 0);
      seen.at<std::uint8_t>(p) = 1;
      ++points;
    }
  }
  CHECK(points == cv::countNonZero(edges));
  // The same chains from a contiguous copy.
  const EdgeChains copy = parseEdgeChains(edges.clone(), {2});
  REQUIRE(copy.chains.size() == chains.chains.size());
  for (std::size_t i = 0; i < copy.chains.size(); ++i) {
    CHECK(copy.chains[i].points == chains.chains[i].points);
    CHECK(copy.chains[i].closed == chains.chains[i].closed);
  }
}
