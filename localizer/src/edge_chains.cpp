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
  // A flat copy with a one-pixel frame of zeros: neighbours are fixed offsets and need no
  // bounds check (this stage is most of the localizer's time after Canny).
  const int w = edges.cols + 2, h = edges.rows + 2;
  std::vector<std::uint8_t> on(static_cast<std::size_t>(w) * h, 0);
  // The edge pixels in raster order (cv::findNonZero is vectorised); the passes below
  // visit only these.
  std::vector<cv::Point> nonzero;
  cv::findNonZero(edges, nonzero);
  std::vector<int> edge_pixels;
  edge_pixels.reserve(nonzero.size());
  for (const cv::Point& q : nonzero) {
    const int i = (q.y + 1) * w + q.x + 1;
    on[static_cast<std::size_t>(i)] = 1;
    edge_pixels.push_back(i);
  }
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kSteps[k].y * w + kSteps[k].x;
  const auto toPoint = [w](int i) { return cv::Point(i % w - 1, i / w - 1); };

  EdgeChains out;
  const auto trace = [&](int start) {
    EdgeChain chain;
    int p = start;
    on[static_cast<std::size_t>(p)] = 0;
    chain.points.push_back(toPoint(p));
    for (;;) {
      int next = -1;
      for (const int o : offset) {
        if (on[static_cast<std::size_t>(p + o)]) {
          next = p + o;
          break;
        }
      }
      if (next < 0) break;
      p = next;
      on[static_cast<std::size_t>(p)] = 0;
      chain.points.push_back(toPoint(p));
    }
    const cv::Point gap = chain.points.back() - chain.points.front();
    chain.closed = chain.points.size() > 2 && std::abs(gap.x) <= 1 && std::abs(gap.y) <= 1;
    if (static_cast<int>(chain.points.size()) < options.min_points) {
      ++out.dropped_short;
    } else {
      out.chains.push_back(std::move(chain));
    }
  };

  // Chain ends first, so that open curves are traced end to end; then what is left
  // (closed curves).
  for (const int i : edge_pixels) {
    if (!on[static_cast<std::size_t>(i)]) continue;
    int n = 0;
    for (const int o : offset) n += on[static_cast<std::size_t>(i + o)];
    if (n == 1) trace(i);
  }
  for (const int i : edge_pixels) {
    if (on[static_cast<std::size_t>(i)]) trace(i);
  }
  return out;
}

}  // namespace omnipitch
