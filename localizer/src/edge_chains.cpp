#include "omnipitch/localizer/edge_chains.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstring>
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
  // A copy with a one-pixel frame of zeros: neighbours are fixed offsets and need no
  // bounds check (this stage is most of the localizer's time after Canny).
  cv::Mat framed;
  cv::copyMakeBorder(edges, framed, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  const int w = framed.cols;
  std::uint8_t* const on = framed.ptr<std::uint8_t>();
  // The edge pixels in raster order, the passes below visit only these. Edges are a few
  // percent of the image: the scan skips 32 zero pixels at a time, four 64-bit words
  // (cv::findNonZero, which looks at every pixel, was two thirds of this stage).
  std::vector<int> edge_pixels;
  const std::size_t total = framed.total();
  std::size_t i = 0;
  for (; i + 32 <= total; i += 32) {
    std::uint64_t words[4];
    std::memcpy(words, on + i, sizeof words);
    if ((words[0] | words[1] | words[2] | words[3]) == 0) continue;
    for (std::size_t k = 0; k < 4; ++k) {
      if (words[k] == 0) continue;
      for (std::size_t b = i + 8 * k; b < i + 8 * k + 8; ++b)
        if (on[b] != 0) edge_pixels.push_back(static_cast<int>(b));
    }
  }
  for (; i < total; ++i)
    if (on[i] != 0) edge_pixels.push_back(static_cast<int>(i));
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kSteps[k].y * w + kSteps[k].x;
  const auto toPoint = [w](int i) { return cv::Point(i % w - 1, i / w - 1); };

  EdgeChains out;
  const auto trace = [&](int start) {
    EdgeChain chain;
    int p = start;
    on[p] = 0;
    chain.points.push_back(toPoint(p));
    for (;;) {
      int next = -1;
      for (const int o : offset) {
        if (on[p + o] != 0) {
          next = p + o;
          break;
        }
      }
      if (next < 0) break;
      p = next;
      on[p] = 0;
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
  for (const int k : edge_pixels) {
    if (on[k] == 0) continue;
    int n = 0;
    for (const int o : offset) n += on[k + o] != 0;
    if (n == 1) trace(k);
  }
  for (const int k : edge_pixels) {
    if (on[k] != 0) trace(k);
  }
  return out;
}

}  // namespace omnipitch
