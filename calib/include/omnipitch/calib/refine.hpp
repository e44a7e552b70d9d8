#pragma once
// Self-calibration on the field (`omnipitch calib refine`): the mirror center and the
// radial polynomial of a RadialCalibration refitted, together with every frame's pose, to
// the edge pixels of the field lines in frames taken on a known field. No carpet, no table.
//
// Unknowns: the center c (pixels), the coefficients c_k of D(rho) (radial_calibration.hpp),
// if asked the view's tilt (two angles), and each frame's pose field_from_robot (x, y,
// theta). An edge pixel p of frame f lands at
//
//   q = pose_f * T(D(rho) (p - c) / rho),   rho = |p - c|,
//
// where T is the tilt's map (the identity without one), and its residual is q's distance d
// to the nearest line centerline less the offset e of a Canny edge from it, in pixels:
// divided by sigma, how far q moves on the floor per pixel along the line's normal there
// (from the round's starting polynomial and tilt, so that the fit cannot shrink residuals
// by stretching D where the floor is coarse). Canny finds both sides of every line, wide or
// thin, at
//
//   e = sqrt(h^2 + s^2) pixels,   h: half the line's width in the image, pixels,
//
// where s, the edge spread of the image's blur and of Canny's own smoothing, is fitted
// too (about 1.1 px on rendered frames). Taking e = h, or 0 for thin far lines, biased
// D(rho) 3-6 cm long at 5-6 m.
//
// The fit minimizes a truncated Cauchy loss of these residuals by Levenberg-Marquardt
// (Ceres Solver), each pixel's nearest line picked again at every step, under gates that
// narrow from coarse to fine: a starting calibration 15 px off puts the lines 10 px and more from
// their edges, and what is left outside the last gate (the edges of robots, people, goals,
// the carpet's border) does not pull. The coarse gates fit the edges to the centerlines
// (e = 0): with the edge model, a pose one line width off along both axes is a minimum
// too, every edge on the other side of its line. A weak prior holds D(rho) to the start's
// where no line is seen (one pixel's worth of evidence every `prior_step_px` of radius,
// which a frame's hundreds of line pixels there outweigh), and a barrier keeps it growing.
//
// A 1-degree mirror tilt bends the floor's image out of every radial profile (24 cm off
// at 1-2 m, 1.45 m at 4-6 m, about the best center); with the tilt fitted too, 3.4 cm on
// rendered frames out to 6 m (the tilt model's own best on the exact floor points: 2.2 cm).
//
// Starting poses come from the localizer at the starting calibration, and with a
// calibration 15 px off some are wrong by a metre and more. So the fit runs in rounds:
// every frame observed (localized) at the calibration so far, then fitted again from it.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omnipitch/field/nearest_line_grid.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// One frame taken on the field: edge pixels of its field lines (outliers allowed) and
/// a starting pose at the starting calibration (the localizer's).
struct RefineFrame {
  RefineFrame() = default;
  // Three arguments: an accepted pose, as a test or a tracked pose gives it.
  RefineFrame(std::string name_, std::vector<Eigen::Vector2d> pixels_, Pose2 start_,
              bool accepted_ = true, std::string refusal_ = "")
      : name(std::move(name_)),
        pixels(std::move(pixels_)),
        start(start_),
        accepted(accepted_),
        refusal(std::move(refusal_)) {}

  std::string name;
  std::vector<Eigen::Vector2d> pixels;
  Pose2 start;  // field_from_robot
  // Whether the localizer accepted the pose, and why not (poseFailureText). A refused pose
  // may start a round (a calibration that is off is what makes the localizer refuse), but
  // the last round fits only accepted ones.
  bool accepted = true;
  std::string refusal;
};

struct RefineOptions {
  bool fit_center = true;         // else the center stays
  bool fit_radial = true;         // else the polynomial stays
  bool fit_tilt = false;          // the view's tilt (radial_calibration.hpp)
  double viewpoint_height_m = 0;  // the tilt's; 0: the starting calibration's tilt has it
  std::vector<double> gates_px{16.0, 8.0, 4.0, 2.5};  // residual gates, coarse to fine
  int centerline_gates = 2;    // the first ones fit the lines' centerlines, not their edges
  double loss_scale_px = 1.0;  // the Cauchy loss's scale
  int max_steps = 40;          // Levenberg-Marquardt steps per gate
  double tolerance_px = 1e-3;  // converged: no pixel moves more
  double prior_step_px = 4.0;
  int max_pixels_per_frame = 4000;  // more are thinned evenly (every k-th)
  int rounds = 2;                   // observe at the calibration so far, fit; again
  // Leave each distinct pose's frames out in turn and refit the last gate without them:
  // how far the center and the floor distances move (RefineResult::uncertainty).
  bool jackknife = false;
  // Fit refused poses in the last round too: only for a caller that judges the result on
  // its own (the center check, which writes no calibration and where a center that is off
  // is what makes the localizer refuse; the bootstrap, which refuses a result whose
  // frames' poses at it are refused or degenerate).
  bool refused_in_last_round = false;

  /// Throws InputError naming the option and the value.
  void check() const;
};

/// Residuals of a set of edge pixels at a calibration and poses.
struct RefineResiduals {
  int points = 0;       // pixels the calibration maps (within its radii)
  double median_m = 0;  // |d - e|, metres
  double p90_m = 0;
  double median_px = 0;    // |residual|, pixels
  double within_gate = 0;  // share of points within the last gate
};

struct RefinedFrame {
  std::string name;
  Pose2 start, refined;
  RefineResiduals before, after;
};

/// Residuals by floor distance (at the calibration each side is measured with).
struct RefineDistanceBand {
  double from_m = 0, to_m = 0;
  RefineResiduals before, after;
};

/// Two poses this near (metres) and this alike (degrees) are one: frames taken there do not
/// fix a center apart from the pose. Fewer than kMinDistinctPoses distinct poses are
/// degenerate (RefineResult::degenerate).
inline constexpr double kDistinctPoseM = 0.3;
inline constexpr double kDistinctPoseDeg = 10.0;
inline constexpr std::size_t kMinDistinctPoses = 3;
/// Of the line edge pixels within the last gate, fewer than this share along the field's
/// less seen axis is degenerate: lines of one direction (a robot along a touch line, the
/// circle out of view) leave the center free along them.
inline constexpr double kMinMinorDirectionShare = 0.05;
/// With the radial law fitted, fewer than kMinFarPixels of them kFarM or more from the
/// robot is degenerate: the polynomial there would be the start's, not the frames'.
inline constexpr double kFarM = 2.0;
inline constexpr std::size_t kMinFarPixels = 200;

/// Each pose's group: poses within `apart_m` and `apart_deg` of a group's first pose join
/// it (greedily, in order); labels 0, 1, ... in order of their first pose.
std::vector<int> poseGroups(const std::vector<Pose2>& poses, double apart_m = kDistinctPoseM,
                            double apart_deg = kDistinctPoseDeg);
/// How many groups poseGroups makes of `poses`.
std::size_t distinctPoses(const std::vector<Pose2>& poses);

/// How far the fit's result may be off, by the leave-one-pose-out jackknife: the spread of
/// the refits without each distinct pose's frames, sqrt((n - 1) / n sum (x_i - mean)^2).
/// Unlike the normal matrix's covariance, which takes every edge pixel for an independent
/// measurement (0.03 px for the center on four frames, 0.04 px on one), it sees how much
/// one pose's view of the field pulls the result.
struct RefineUncertainty {
  std::size_t poses = 0;               // distinct poses left out in turn
  Eigen::Vector2d center_sd_px{0, 0};  // x, y
  struct Distance {
    double distance_m = 0;  // at the result's radius for it
    double sd_m = 0;        // of the refits' floor distance there
  };
  std::vector<Distance> distances;  // at 1, 2, 3, 4, 5, 6 m where the result and two refits reach
};

struct RefineResult {
  explicit RefineResult(RadialCalibration fitted) : calibration(std::move(fitted)) {}

  RadialCalibration calibration;     // the start's radii and mask, the fitted center and D
  std::vector<RefinedFrame> frames;  // those of the last round
  // Frames left out of the last round, each "name: why" (no pose, under 20 pixels on the
  // field, or a refused pose).
  std::vector<std::string> left_out;
  double edge_spread_px = 0;                    // s, fitted
  std::vector<RefineDistanceBand> by_distance;  // bands with points on either side
  Eigen::Vector2d center_shift_px{0, 0};        // refined minus start
  RefineResiduals before, after;                // all frames together
  struct Gate {
    int round = 1;
    double gate_px = 0;
    bool edges = true;  // the edge model (else the centerlines)
    int steps = 0;
    bool converged = false;  // the last step moved no pixel more than tolerance_px
    double last_step_px = 0;
    double cost = 0;  // the loss after the gate's last step
  };
  std::vector<Gate> gates;
  bool converged = false;            // at the last gate of the last round
  std::size_t distinct_poses = 0;    // among the frames of the last round (poseGroups)
  std::size_t far_pixels = 0;        // line edge pixels within the last gate, kFarM or more out
  double minor_direction_share = 0;  // of them, the share along the less seen field axis
  // Why the result is not to be written ("": it may be): fitting the center or the radial
  // law on fewer than kMinDistinctPoses distinct poses, or on lines of one direction
  // (kMinMinorDirectionShare); fitting the radial law on too few pixels far out
  // (kMinFarPixels).
  std::string degenerate;
  // With options.jackknife and enough poses; the calibration then carries its distances'
  // sd (RadialCalibration::floorSd).
  std::optional<RefineUncertainty> uncertainty;
};

/// The result as JSON (the report of `calib refine`): center and its shift, tilt, convergence, each
/// gate, the residuals before and after, by frame and by distance band. Poses in metres and
/// degrees.
nlohmann::json toJson(const RefineResult& result);

/// Observes frame `index` at `calibration`: its edge pixels and a pose there; none when
/// the frame gives no pose at it.
using RefineObserver =
    std::function<std::optional<RefineFrame>(std::size_t index, const RadialCalibration&)>;

/// The frames `names` (one per index), observed afresh every round. Throws
/// InputError for bad options, no frames, a round in which no frame has a pose with 20
/// pixels or more on the field, or a last round in which no such pose is accepted: a
/// calibration is not refitted on evidence the localizer refuses (noise, another field).
RefineResult refineCalibration(const RadialCalibration& start, const NearestLineGrid& field,
                               const std::vector<std::string>& names, const RefineObserver& observe,
                               const RefineOptions& options = {});

/// One round on frames observed once (rounds in `options` is ignored).
RefineResult refineCalibration(const RadialCalibration& start, const NearestLineGrid& field,
                               const std::vector<RefineFrame>& frames,
                               const RefineOptions& options = {});

}  // namespace omnipitch
