#include "omnipitch/localizer/edge_chains.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstring>
#include <string>

#include "omnipitch/common/error.hpp"

namespace omnipitch {
namespace {

// 4-neighbours first, then the diagonals.
const cv::Point kSteps[8] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};

// The edge pixels as one bit each, in an image with a one-pixel frame of zeros:
// neighbours are fixed offsets and need no bounds check, and the bits (100 kB for
// 1024 x 768) stay in the cache while chains are traced. A byte copy (cv::copyMakeBorder,
// 790 kB written a frame) made the stage about a tenth slower. A pixel is its index in
// the framed image.
class EdgeBits {
 public:
  explicit EdgeBits(const cv::Mat& edges)
      : w_(edges.cols + 2), bits_((static_cast<std::size_t>(w_) * (edges.rows + 2) + 63) / 64, 0) {
    for (int k = 0; k < 8; ++k) offsets_[k] = kSteps[k].y * w_ + kSteps[k].x;
    // The edge pixels in raster order, the tracing visits only these. Edges are a few
    // percent of the image: the scan skips 32 zero pixels at a time, four 64-bit words
    // (cv::findNonZero, which looks at every pixel, was two thirds of this stage).
    for (int v = 0; v < edges.rows; ++v) {
      const std::uint8_t* row = edges.ptr<std::uint8_t>(v);
      int u = 0;
      const auto word = [row](int at) {
        std::uint64_t w;
        std::memcpy(&w, row + at, sizeof w);
        return w;
      };
      for (; u + 32 <= edges.cols; u += 32) {
        if ((word(u) | word(u + 8) | word(u + 16) | word(u + 24)) == 0) continue;
        for (int k = u; k < u + 32; k += 8) {
          if (word(k) == 0) continue;
          for (int b = k; b < k + 8; ++b)
            if (row[b] != 0) add(v, b);
        }
      }
      for (; u < edges.cols; ++u)
        if (row[u] != 0) add(v, u);
    }
  }

  bool on(int i) const { return ((bits_[i >> 6] >> (i & 63)) & 1u) != 0; }
  void clear(int i) { bits_[i >> 6] &= ~(std::uint64_t{1} << (i & 63)); }
  cv::Point point(int i) const { return cv::Point(i % w_ - 1, i / w_ - 1); }
  const std::vector<int>& pixels() const { return pixels_; }  // raster order
  const int (&offsets() const)[8] { return offsets_; }        // kSteps' neighbours

 private:
  void add(int v, int u) {
    const int i = (v + 1) * w_ + u + 1;
    bits_[i >> 6] |= std::uint64_t{1} << (i & 63);
    pixels_.push_back(i);
  }

  int w_;
  std::vector<std::uint64_t> bits_;
  std::vector<int> pixels_;
  int offsets_[8];
};

}  // namespace

void EdgeChainOptions::check() const {
  if (min_points < 2)
    throw InputError("edge chain option 'min_points' = " + std::to_string(min_points) +
                     ": expected >= 2");
}

EdgeChains parseEdgeChains(const cv::Mat& edges, const EdgeChainOptions& options) {
  options.check();
  if (edges.type() != CV_8U) throw InputError("edge image must be CV_8U");
  EdgeBits bits(edges);

  EdgeChains out;
  // A chain is traced into `path`, which keeps its capacity from chain to chain, and
  // copied out at its length: one allocation per kept chain, none for a short one.
  std::vector<cv::Point> path;
  const auto trace = [&](int start) {
    path.clear();
    int p = start;
    bits.clear(p);
    path.push_back(bits.point(p));
    for (;;) {
      int next = -1;
      for (const int o : bits.offsets()) {
        if (bits.on(p + o)) {
          next = p + o;
          break;
        }
      }
      if (next < 0) break;
      p = next;
      bits.clear(p);
      path.push_back(bits.point(p));
    }
    if (static_cast<int>(path.size()) < options.min_points) {
      ++out.dropped_short;
      return;
    }
    EdgeChain chain;
    const cv::Point gap = path.back() - path.front();
    chain.closed = path.size() > 2 && std::abs(gap.x) <= 1 && std::abs(gap.y) <= 1;
    chain.points.assign(path.begin(), path.end());
    out.chains.push_back(std::move(chain));
  };

  // Chain ends first, so that open curves are traced end to end; then what is left
  // (closed curves). An end has one neighbour: the count stops at a second, as most
  // pixels lie inside a chain.
  for (const int k : bits.pixels()) {
    if (!bits.on(k)) continue;
    int n = 0;
    for (const int o : bits.offsets()) {
      if (bits.on(k + o) && ++n == 2) break;
    }
    if (n == 1) trace(k);
  }
  for (const int k : bits.pixels()) {
    if (bits.on(k)) trace(k);
  }
  return out;
}

}  // namespace omnipitch
