#pragma once
// Stage 6 (paper Sec. III-E): the center circle. Two segments that follow each other on
// one edge chain and both lie on an arc of the circle have normals (through their
// midpoints) that meet at the circle's center. Every such pair whose normals meet about
// one circle radius (from the field spec) from both midpoints gives a candidate; the
// candidate with the most candidates near it wins, and the mean of those is the center.
//
//        ___               m1, m2: midpoints of neighbouring segments
//      /  m1 \  <- s1      n1, n2: their normals, meeting at c
//     | n1 \  |            |c - m1| ~ |c - m2| ~ R  ->  c is a candidate
//     m2 -- c |
//      \ ___ /
//
// Departures from the paper: a segment is paired not only with the next one on its chain
// but with the next few, and the winning cluster's center is refined by a least-squares
// fit of a circle of the known radius to the end points of the segments that voted for
// it (Gauss-Newton, a few steps), which averages over all of them instead of over the
// candidates only. The vote also yields runners-up (each cluster set aside in turn), for
// the model fit (model_fit.hpp) to choose among.

#include <Eigen/Core>

#include <vector>

#include "omnipitch/localizer/hough_filter.hpp"
#include "omnipitch/localizer/line_segments.hpp"

namespace omnipitch {

struct CenterCircleOptions {
  double radius_m = 2.0;            // the circle's radius (from the field spec)
  double radius_tolerance_m = 0.6;  // |c - m| may differ this much from the radius (far
                                    // arcs rectify coarsely: 13 cm per pixel at 8 m)
  double min_normal_angle_deg = 2;  // normals closer to parallel meet too far off to trust
  double vote_radius_m = 0.5;       // candidates this close support each other
  int max_pair_gap = 5;             // pair each segment with the next this many on its chain
                                    // (longer baselines steady the far circles)
  int min_votes = 4;                // fewer: no circle
  int max_clusters = 4;             // hypotheses kept for the model fit (best first)
  int min_cluster_votes = 2;        // a weaker cluster is no hypothesis
  bool refine = true;               // the least-squares refinement above

  void check() const;
};

struct CircleCluster {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  // robot frame
  int votes = 0;                                       // candidates in the cluster
  double fit_rms_m = 0.0;                              // of the refined circle, if refined
};

struct CenterCircle {
  bool ok = false;                                     // the winner has min_votes
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  // the winner's (robot frame)
  int votes = 0;
  double fit_rms_m = 0.0;
  std::vector<CircleCluster> clusters;      // winner first, then the runners-up
  std::vector<Eigen::Vector2d> candidates;  // all of them (diagnostics, plots)
};

/// `kept` are the Hough segments that passed the noise filter, `image` the segments they
/// came from (for chain neighbourhood).
CenterCircle findCenterCircle(const std::vector<HoughSegment>& kept, const LineSegments& image,
                              const CenterCircleOptions& options);

}  // namespace omnipitch
