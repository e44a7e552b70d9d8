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

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "omnipitch/field/nearest_line_grid.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/hough_filter.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

struct ModelFitOptions {
  double sample_step_m = 0.25;        // each kept segment cut into pieces at most this long,
                                      // a point at the middle of each
  double coarse_sample_step_m = 0.5;  // the localizer scores its hypotheses on these
  int refined_hypotheses = 2;         // and refines this many of the best,
  int fallback_hypotheses = 6;        // and this many more while the best refined fit
                                      // would be refused,
  double runner_up_share = 0.3;       // those with at least this share of the best's score
  double inlier_base_m = 0.10;        // a point is an inlier within base + per_m * its range of
  double inlier_per_m = 0.02;         // a line (the floor's resolution coarsens with range)
  // How well the calibration is known by distance (RadialCalibration::floorSd, which
  // makeLocalizer copies here): a point's tolerance grows by calibration_sd_factor times
  // the sd at its range, so that the evidence checks, which all count points within it,
  // expect what the calibration cannot promise. Empty: the calibration taken as exact.
  std::vector<FloorSd> calibration_sd;
  double calibration_sd_factor = 2.0;
  // The floor one pixel spans radially at each range, every kFloorPerPxStepM from 0
  // (RadialCalibration::floorPerPixelM, which makeLocalizer copies here when inlier_px > 0): the
  // evidence checks (evidenceToleranceM) count a point as on a line within at least inlier_px of
  // it, for a line's edge is found to a pixel or so. The linear law holds that on the hyperbolic
  // mirror (13 cm a pixel at 8 m); the far floor of a parabolic, spherical or equiangular mirror
  // spans 30-60 cm a pixel there, and every line seen there fell outside the law. The refinement
  // keeps the law's tolerance: on blurred frames (scenes/tracking/fast_turns.json) the wider one
  // there doubled the track's median error. Empty: the linear law alone. Off (0) by default for
  // now: at 2 the parabolic and equiangular cameras are posed on 100 and 98 % of the standard
  // scene's frames instead of 60 and 63 %, but the narrow-lens mirror's bootstrapped calibration no
  // longer localizes within 0.5 cm of its true one (3.21 against 2.49 cm at the median; the true
  // one gains, the bootstrapped does not). Sweep path fit.inlier_px.
  std::vector<double> floor_per_px_m;
  double inlier_px = 0.0;
  // The refinement's tolerance (inlierToleranceM) at least this many pixels of the floor too;
  // 0, off, by default: on the blurred fast_turns track of the hyperbolic mirror 2 pixels
  // doubled the median error. A camera whose far floor spans decimetres a pixel needs it: on
  // one of d = a tan(b rho) (39 cm a pixel at 8 m) the localizer with its own calibration and
  // inlier_px 2 alone is 11 cm off at the median. Sweep path fit.refine_inlier_px.
  double refine_inlier_px = 0.0;
  // The refinement's weights: each inlier's 1 / tolerance^2, or 1 / (weight_px pixels of the
  // floor at its range)^2 where that is less (a far line's edge is found a fraction of a
  // pixel off, and a pixel there spans decimetres); the tolerance, and so the inliers and
  // the scores, as they are. 0, off, by default: at 5 the four gated scenes' p95 falls by
  // 0.1-0.8 cm and the heading's p95 rises by 0.01-0.03 deg (docs/localizer.md). Sweep
  // path fit.weight_px.
  double weight_px = 0.0;
  // The refinement's residual: a point's distance from its line's centerline less this share
  // of half the paint's width (0 .. 1). The points lie on the paint's edges, which Canny
  // finds, not on its centerline: where one edge of a line alone is seen (a far line, a line
  // half hidden) the residual to the centerline pulls the pose toward it by up to half a
  // line's width. The inliers, the tolerances, the scores and the capture's wider first
  // refinement (hypothesis_capture_m) measure from the centerline as before. 0, off, by
  // default: at 0.5 every median, p95 and worst frame of eight rendered scenes falls
  // (docs/localizer.md), but through cameras whose far floor spans decimetres a pixel the
  // bootstrap fits worse (a line a pixel wide has its edges where the blur puts them); more
  // than 0.5 lets a few frames fit far worse. Sweep path fit.edge_share.
  double edge_share = 0.0;
  int iterations = 6;  // Gauss-Newton steps; each re-picks inliers and lines
  bool refine = true;  // false: score only, the pose stays as given
  // A hypothesis whose refined fit the localizer would refuse (too few of its points on
  // the field near a line) is refined again, with fitFieldModel's capture_m this, and the
  // better fit kept: a start as far off as the line hypotheses' vote cells and strips
  // leave it (0.2 + 0.25 m) sees too few inliers at the tolerance alone to move. Only
  // then: on blurred frames (scenes/tracking/fast_turns.json) the wider refinement of
  // every hypothesis settled 0.6 cm further from the truth at the median.
  double hypothesis_capture_m = 0.25;
  // The lines of the model that the camera sees clearly at the pose must show in the
  // frame: their centerlines sampled this finely, out to this range, where a kept
  // segment within the inlier tolerance and of the line's direction supports a point.
  double support_step_m = 0.25;
  double support_range_m = 5.0;
  double support_angle_deg = 20.0;

  void check() const;
  /// A point's inlier tolerance at `range_m` from the robot in the refinement, metres:
  /// toleranceM's, at least refine_inlier_px pixels of the floor there.
  double inlierToleranceM(double range_m) const {
    return toleranceM(range_m,
                      refine_inlier_px > 0 ? refine_inlier_px * floorPerPxAt(range_m) : 0.0);
  }
  /// The evidence checks' tolerance at `range_m`: inlierToleranceM's, but at least
  /// inlier_px pixels of the floor there.
  double evidenceToleranceM(double range_m) const {
    return toleranceM(range_m, inlier_px * floorPerPxAt(range_m));
  }
  /// base + per_m * range, or `at_least_m` if that is more, plus the calibration's sd term.
  double toleranceM(double range_m, double at_least_m) const {
    return std::max(inlier_base_m + inlier_per_m * range_m, at_least_m) +
           calibration_sd_factor * floorSdAt(calibration_sd, range_m);
  }
  /// floor_per_px_m at `range_m`, linearly between its entries, the last one's beyond.
  double floorPerPxAt(double range_m) const;
};

constexpr double kOnFieldMarginM = 0.25;
constexpr double kFloorPerPxStepM = 0.25;  // ModelFitOptions::floor_per_px_m's spacing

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

/// The evidence of lines the model lacks: points of the kept segments (sampled as
/// samplePoints does) that land at `field_from_robot` on the run-off around the field
/// (beyond kOnFieldMarginM of its outer lines, within its border_m), on segments that run
/// along one of the field's axes within `max_turn_deg`, and not near a line. A field spec
/// too small for the field puts the real field's lines there, and so does a calibration
/// that maps the outer lines too far; clutter on the run-off (a goal, a table, a person)
/// seldom runs along the axes. Points on an edge the field spec declares on its run-off
/// (run_off_edges_m: a carpet's edge, tape) are expected there and do not count. Besides
/// how many, where: how far beyond the field's outer
/// lines they lie and beyond which line most of them are, so that a refusal can tell a
/// field spec that is too small (the real lines metres out) from a carpet's edge or tape
/// a hand's width beyond the line.
struct LinesBeyond {
  int points = 0;
  double median_outside_m = 0;  // max(|x| - length / 2, |y| - width / 2), median over them
  std::string side;  // "+x goal line", "-x goal line", "+y touch line", "-y touch line"; ""
};
LinesBeyond linesBeyondField(const std::vector<HoughSegment>& kept, const NearestLineGrid& model,
                             const Pose2& field_from_robot, const ModelFitOptions& options,
                             double max_turn_deg = 5.0);

/// Lines near the robot: segments the noise filter dropped as passing within
/// min_line_distance_m of the robot (HoughRejection::kThroughRobot, the radial streaks of
/// robots and posts) that lie on one line of the model at `field_from_robot` all along:
/// both ends and every sample point within the inlier tolerance of the nearest centerline,
/// the ends' nearest centerline points in the segment's direction (within
/// support_angle_deg) and at least half its length apart. A robot standing on a line sees
/// that line run through the middle of its view; a streak seldom lies on a line's whole
/// length. They move from `hough->rejected` to the end of `hough->kept`; returns how many.
int admitNearLines(HoughSegments* hough, const NearestLineGrid& model,
                   const Pose2& field_from_robot, const ModelFitOptions& options);

/// A point of a line's centerline (field frame) and the line's direction there.
struct ModelLinePoint {
  Eigen::Vector2d p;
  double direction_rad;  // modulo pi
};

/// The model's straight lines and arcs (not the marks) sampled at most `step_m` apart.
std::vector<ModelLinePoint> modelLinePoints(const FieldModel& model, double step_m);

/// The evidence the model's lines give against a pose: of their points that the camera
/// sees clearly at it, how many the frame's segments support. `in_view` must leave out
/// what robots hide: the localizer's leaves out dark pixels (Localizer::inClearView), and
/// the right pose of scenes/occlusion/circle_100.json, whose circle robots hide, then has
/// 1.0 supported instead of 0.30; wrong poses of a field spec a third of the field's size
/// 0.28 and less.
struct LineSupport {
  int in_view = 0;    // model line points in clear view: within support_range_m, where
                      // `in_view` says the camera sees the floor, on a line that does not
                      // pass within `min_line_distance_m` of the robot (the noise filter
                      // drops those segments)
  int supported = 0;  // of those, near a kept segment of the line's direction
  double share = 0;   // supported / in_view; 0 when none is in view
};

/// `in_view` takes a robot-frame floor point.
LineSupport lineSupport(const std::vector<ModelLinePoint>& model_points,
                        const std::vector<HoughSegment>& kept, const Pose2& field_from_robot,
                        const std::function<bool(const Eigen::Vector2d&)>& in_view,
                        double min_line_distance_m, const ModelFitOptions& options);

/// Points of the kept segments, robot frame: the middles of equal pieces of each segment,
/// at most `sample_step_m` long.
std::vector<Eigen::Vector2d> samplePoints(const std::vector<HoughSegment>& kept,
                                          double sample_step_m);

/// The number of `points` (robot frame) near a line at each of `poses`: the score alone.
std::vector<int> countInliers(const std::vector<Eigen::Vector2d>& points,
                              const NearestLineGrid& model, const std::vector<Pose2>& poses,
                              const ModelFitOptions& options);

/// Scores `initial` on `points` (robot frame) and, if asked, refines it; with `capture_m`
/// > 0, from where a refinement at tolerances capture_m wider takes `initial`.
ModelFit fitFieldModel(const std::vector<Eigen::Vector2d>& points, const NearestLineGrid& model,
                       const Pose2& initial, const ModelFitOptions& options,
                       double capture_m = 0.0);

}  // namespace omnipitch
