#pragma once
// Stage 1, the Canny parser the reference paper had not finished (Sec. III-A): the edge
// image becomes ordered chains of 8-connected edge pixels, each a path along one edge
// curve, so that pixels next to each other on the curve are next to each other in memory.
//
// Tracing starts at chain ends (pixels with one edge neighbour) in raster order, then at
// any pixel left (closed curves). Each step goes to an unvisited neighbour, a 4-neighbour
// before a diagonal one, which keeps the path on the one-pixel-wide Canny curve. At a
// junction the chain goes on along one branch; the others become chains of their own,
// traced from their far ends.

#include <opencv2/core.hpp>

#include <vector>

namespace omnipitch {

struct EdgeChainOptions {
  int min_points = 10;  // shorter chains are dropped (speckle), pixels

  void check() const;
};

struct EdgeChain {
  std::vector<cv::Point> points;  // consecutive points are 8-neighbours
  bool closed = false;            // the last point neighbours the first
};

struct EdgeChains {
  std::vector<EdgeChain> chains;
  int dropped_short = 0;  // chains under min_points (diagnostics)
};

/// `edges`: CV_8U, non-zero on an edge.
EdgeChains parseEdgeChains(const cv::Mat& edges, const EdgeChainOptions& options);

}  // namespace omnipitch
