#pragma once
// Stage 9, an extension of the paper: the pose checked against, and refined on, the whole
// field model. The paper stops at the circle's center and the center line; a far circle
// spans few pixels (13 cm per pixel radially at 8 m), so its center and with it the pose
// are coarse, and a wrong circle (a corner arc, a robot's outline) gives a wrong pose that
// nothing questions. Here points sampled along every kept segment are moved into the
// field at the pose and scored by their distance to the nearest painted line:
//   - the score (the share of points near a line) picks the best of several circle
//     hypotheses and is the pose's confidence;
//   - Gauss-Newton on the inliers' point-to-line distances then refines the pose on all
//     lines seen, near ones weighted more (the rectified floor is finer near the robot).
// The field is symmetric about its center spot, so a pose and its twin score the same.

#include <Eigen/Core>

#include <vector>

#include "omnipitch/field/nearest_line_grid.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/hough_filter.hpp"

namespace omnipitch {

struct ModelFitOptions {
  double sample_step_m = 0.25;        // each kept segment cut into pieces at most this long,
                                      // a point at the middle of each
  double coarse_sample_step_m = 0.5;  // the localizer scores its hypotheses on these
  int refined_hypotheses = 2;         // and refines this many of the best,
  double runner_up_share = 0.8;       // those with at least this share of the best's score
  double inlier_base_m = 0.10;        // a point is an inlier within base + per_m * its range of
  double inlier_per_m = 0.02;         // a line (the floor's resolution coarsens with range)
  int iterations = 6;                 // Gauss-Newton steps; each re-picks inliers and lines
  bool refine = true;                 // false: score only, the pose stays as given

  void check() const;
};

constexpr double kOnFieldMarginM = 0.25;

struct ModelFit {
  Pose2 field_from_robot;        // the refined pose (the input one when !refine)
  int points = 0;                // sampled points
  int inliers = 0;               // near a line at the final pose
  double inlier_fraction = 0.0;  // inliers / points: the confidence
  double inlier_rms_m = 0.0;     // over the inliers
  // The Gauss-Newton normal matrix J^T W J of the inliers at the pose, (x, y, theta): how
  // well the lines seen pin each direction down. Lines of one direction alone leave the
  // pose free along them (a near-zero eigenvalue); a tracker weighs its correction by it.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  // The fit a user reads, over the points that land on the field at the pose (within
  // kOnFieldMarginM of its outer lines: beyond, the floor has no lines to fit, only the
  // carpet's edge, walls and tables): their distance to the nearest line centerline,
  // median and 90th percentile, the share within 15 cm, and the share of inliers, which
  // is the pose's confidence.
  int on_field = 0;
  double on_field_inlier_fraction = 0.0;
  double median_distance_m = 0.0;
  double p90_distance_m = 0.0;
  double within_15cm = 0.0;
};

/// Points of the kept segments, robot frame: the middles of equal pieces of each segment,
/// at most `sample_step_m` long.
std::vector<Eigen::Vector2d> samplePoints(const std::vector<HoughSegment>& kept,
                                          double sample_step_m);

/// The number of `points` (robot frame) near a line at `pose`: the score alone.
int countInliers(const std::vector<Eigen::Vector2d>& points, const NearestLineGrid& model,
                 const Pose2& pose, const ModelFitOptions& options);

/// Scores `initial` on `points` (robot frame) and, if asked, refines it.
ModelFit fitFieldModel(const std::vector<Eigen::Vector2d>& points, const NearestLineGrid& model,
                       const Pose2& initial, const ModelFitOptions& options);

}  // namespace omnipitch
