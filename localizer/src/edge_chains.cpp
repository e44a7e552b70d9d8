#include "omnipitch/localizer/edge_chains.hpp"

#include <stdexcept>
#include <string>

namespace omnipitch {
namespace {

// 4-neighbours first, then the diagonals.
const cv::Point kSteps[8] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};

}  // namespace

void EdgeChainOptions::check() const {
  if (min_points < 2)
    throw std::invalid_argument("edge chain option 'min_points' = " + std::to_string(min_points) +
                                ": expected >= 2");
}

EdgeChains parseEdgeChains(const cv::Mat& edges, const EdgeChainOptions& options) {
  options.check();
  if (edges.type() != CV_8U) throw std::invalid_argument("edge image must be CV_8U");
  // A one-pixel frame of zeros spares every neighbour lookup a bounds check.
  cv::Mat on;
  cv::copyMakeBorder(edges != 0, on, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  const auto isOn = [&](cv::Point p) { return on.at<std::uint8_t>(p.y, p.x) != 0; };
  const auto neighbours = [&](cv::Point p) {
    int n = 0;
    for (const cv::Point& s : kSteps) n += isOn(p + s) ? 1 : 0;
    return n;
  };

  EdgeChains out;
  const auto trace = [&](cv::Point start) {
    EdgeChain chain;
    cv::Point p = start;
    on.at<std::uint8_t>(p.y, p.x) = 0;
    chain.points.push_back(p - cv::Point(1, 1));
    for (;;) {
      bool moved = false;
      for (const cv::Point& s : kSteps) {
        if (isOn(p + s)) {
          p += s;
          on.at<std::uint8_t>(p.y, p.x) = 0;
          chain.points.push_back(p - cv::Point(1, 1));
          moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    const cv::Point gap = chain.points.back() - chain.points.front();
    chain.closed = chain.points.size() > 2 && std::abs(gap.x) <= 1 && std::abs(gap.y) <= 1;
    if (static_cast<int>(chain.points.size()) < options.min_points) {
      ++out.dropped_short;
    } else {
      out.chains.push_back(std::move(chain));
    }
  };

  // Chain ends first, so that open curves are traced end to end.
  for (int pass = 0; pass < 2; ++pass) {
    for (int v = 1; v < on.rows - 1; ++v) {
      for (int u = 1; u < on.cols - 1; ++u) {
        const cv::Point p(u, v);
        if (!isOn(p)) continue;
        if (pass == 0 && neighbours(p) != 1) continue;
        trace(p);
      }
    }
  }
  return out;
}

}  // namespace omnipitch
