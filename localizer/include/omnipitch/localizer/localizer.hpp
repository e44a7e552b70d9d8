#pragma once
// The reference paper's self-localization, stage by stage (see each stage's header):
//   Canny edges -> edge chains -> line segments -> rectification -> Hough parameters and
//   noise filter -> principal orientations -> center circle -> center line -> pose pair,
// and then (extensions) the pose checked against and refined on the whole field model
// (model_fit.hpp), choosing among the circle's hypotheses and those of the straight
// lines alone (line_hypotheses.hpp), which hold where the circle is too far or hidden.
// Depends on field and mirror only, so it runs on rendered and on real frames alike.

#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/field/nearest_line_grid.hpp"
#include "omnipitch/localizer/center_circle.hpp"
#include "omnipitch/localizer/edge_chains.hpp"
#include "omnipitch/localizer/edge_detector.hpp"
#include "omnipitch/localizer/hough_filter.hpp"
#include "omnipitch/localizer/line_hypotheses.hpp"
#include "omnipitch/localizer/line_segments.hpp"
#include "omnipitch/localizer/model_fit.hpp"
#include "omnipitch/localizer/pose_from_circle.hpp"
#include "omnipitch/localizer/principal_angles.hpp"
#include "omnipitch/localizer/rectification.hpp"

namespace omnipitch {

/// A circle seen lies on an arc of the model when its center is this near the arc's (half
/// the MSL center circle's radius: room for a calibration that is off).
constexpr double kCircleOnArcM = 1.0;
/// The circle check holds where the circle stage's window of radii (the radius, plus or
/// minus circle.radius_tolerance_m) is narrow: a tolerance under this share of the radius
/// (a window under 3:1). Wider, what it finds clearly need not be the field's circle: on a
/// generated 6 x 4 m lab (a 0.6 m circle, its window 0-1.2 m) right poses left circles of
/// 19 and 22 votes 1.4-1.7 m from every arc, and 2 of its 40 frames were refused for them.
constexpr double kCircleCheckMaxTolerance = 0.5;

struct LocalizerOptions {
  CannyOptions canny;
  EdgeChainOptions chains;
  LineSegmentOptions segments;
  HoughFilterOptions hough;
  PrincipalAngleOptions principal;
  CenterCircleOptions circle;  // radius_m is taken from the field spec
  PoseOptions pose;
  LineHypothesisOptions lines;
  ModelFitOptions fit;
  bool model_fit = true;  // false: the paper's pipeline alone
  // With the model fit: of the segment points on the field at the pose, and those on the
  // run-off around it along the field's axes (linesBeyondField: lines the model lacks),
  // fewer near a line and it is refused, as it is with fewer than min_points_on_field on
  // the field. Measured by scenes/studies/misfit_*.json and tests/e2e/misfit_gates_test.cpp:
  // right poses score 0.77 or more on the rendered scenes (standard, occlusion, lab-like)
  // and on the lab's real frames with the carpet calibration, in full and in dim light;
  // wrong ones (a field spec half to 1.5 times the field's size, a calibration center
  // 10-20 px off, a viewpoint height 5 cm off, a 2-degree tilt) under 0.75. Not yet: a
  // center 5 px off (docs/localizer.md has the table).
  double min_inlier_fraction = 0.75;
  int min_points_on_field = 20;
  // With the model fit: of the model's line points in clear view at the pose (within 5 m,
  // not masked, not hidden by a dark robot), fewer supported by a segment and it is
  // refused ("field lines unseen"). Right poses have 0.77 or more (rendered scenes, the
  // lab's real frames); the wrong poses of a field spec a third of the size 0.28 or less.
  double min_line_support = 0.5;
  // With the model fit: a circle the circle stage found with this many votes or more is
  // paint, and a pose that puts its center kCircleOnArcM or more from the center of every
  // arc of the model whose radius is the circle's (within circle.radius_tolerance_m) is
  // refused ("circle off the field"); 0: no such check. Right poses left circles off the
  // model with at most 8 votes on 1500 frames of five rendered MSL-size scenes; a calibration
  // center 15 px off posed one frame 11 m off by laying its whole center circle (16 votes)
  // over the goal area. Only where the circle's window of radii is narrow
  // (kCircleCheckMaxTolerance): with the default tolerance, on circles of radius over 1.2 m.
  int circle_check_votes = 12;
  // With the model fit: segments through or near the robot that lie on a line at the
  // chosen pose are admitted (admitNearLines) and the pose refined on them too.
  bool near_lines = true;

  /// Every stage's options and the two above; throws InputError naming the
  /// option and the value. The Localizer calls it; a sweep calls it before its first point.
  void check() const;
};

/// A pose tried by the model fit.
struct PoseHypothesis {
  Pose2 field_from_robot;
  bool from_circle;    // else from the straight lines
  int coarse_inliers;  // its score on the coarse sampling
};

/// Milliseconds per stage of one localize() call.
struct StageTimes {
  double canny = 0, chains = 0, segments = 0, rectify = 0, hough = 0, principal = 0, circle = 0,
         pose = 0, lines = 0, fit = 0;
  double afterCanny() const {
    return chains + segments + rectify + hough + principal + circle + pose + lines + fit;
  }
};

struct Localization {
  PoseEstimate estimate;  // ok, failure, pose and twin
  std::string device;     // what ran Canny
  // The frame observed (shared with the caller's, not copied: solve() reads its pixels).
  cv::Mat frame;
  // What each stage produced, for plots and debugging.
  EdgeImage edges;
  EdgeChains chains;
  LineSegments segments;
  RectifiedSegments rectified;
  HoughSegments hough;
  PrincipalAngles principal;
  CenterCircle circle;
  std::vector<PoseHypothesis> hypotheses;  // with the model fit: all tried, best first
  ModelFit fit;         // of the chosen pose (empty without the model fit or without a pose)
  LineSupport support;  // of the chosen pose: the model's lines in clear view, seen or not
  LinesBeyond beyond;   // of the chosen pose: linesBeyondField()
  int near_lines = 0;   // segments near the robot admitted at the chosen pose
  StageTimes ms;
};

/// The edge pixels of the segments the noise filter kept (field lines, mostly), chain point
/// by chain point: what a calibration is refined on (calib/refine.hpp).
std::vector<Eigen::Vector2d> keptEdgePixels(const Localization& observation);

/// The floor the robot's own body hides by default, as a distance from the robot (the
/// center of the view): the body of scenes/assets/camera_robot_body.gltf under the default
/// mirror hides it out to 0.64 m (its mast's top, 2.5 cm under the viewpoint), which is
/// 85 px of the 1024 x 768 frame; 0.7 m leaves the body's outline out with 6 px to spare.
/// A robot's own body is a length, not a share of the mirror: a quarter of the rim's
/// radius, the default before, hid 0.70 m under the default mirror and 0.44 m under
/// scenes/mirrors/narrow_lens.json, whichever robot stood under it.
constexpr double kDefaultBodyRadiusM = 0.7;

/// The search annulus of a frame: from where the calibration maps `body_radius_m` (the
/// floor hidden by the robot's own body) or its smallest radius, whichever is farther,
/// out to the calibration's reach or 3 px inside the mirror's rim, whichever is nearer.
/// `rim_px` 0: the calibration's reach alone; `body_radius_m` 0: no body, the annulus
/// starts at the calibration's smallest radius. Throws InputError when
/// `body_radius_m` is negative, NaN or beyond the calibration's reach.
cv::Mat searchMask(const RadialCalibration& calibration, cv::Size size, double rim_px,
                   double body_radius_m = kDefaultBodyRadiusM);

class Localizer {
 public:
  /// `search_mask`: CV_8U, non-zero in the mirror's useful annulus (empty: everywhere).
  Localizer(Rectifier rectifier, const FieldSpec& field, cv::Mat search_mask,
            LocalizerOptions options = {});
  /// The same on a field's nearest-line grid made beforehand. A grid depends on the field
  /// alone and takes longer to make than the rest of a localizer (13 ms for an MSL field):
  /// whoever makes a localizer per calibration it tries (the bootstrap, the refinement)
  /// makes the grid once and shares it. Throws InputError for a null grid.
  Localizer(Rectifier rectifier, std::shared_ptr<const NearestLineGrid> field, cv::Mat search_mask,
            LocalizerOptions options = {});

  /// observe() then solve(): the pose of one frame from scratch.
  Localization localize(const cv::Mat& frame) const;
  /// Stages 1-5 alone (Canny to the noise filter): what the frame shows, no pose yet.
  /// A tracker fits these segments at its prediction and solves only when it must.
  Localization observe(const cv::Mat& frame) const;
  /// The stages after on an observation: principal orientations, circle, pose pair and
  /// the model fit's choice among the hypotheses.
  void solve(Localization* observation) const;

  const LocalizerOptions& options() const { return options_; }
  /// The field's nearest-line grid the model fit scores on.
  const NearestLineGrid& grid() const { return *grid_; }
  /// Where it searches a frame (CV_8U, non-zero searched; empty: everywhere).
  const cv::Mat& searchMask() const { return detector_.mask(); }

 private:
  // Every hypothesis scored and the best refined by the model fit.
  void chooseByModelFit(Localization* r) const;
  // The pose hypotheses: each circle's with either principal orientation as the field's
  // y axis (the first `*from_circle`), then the lines' (lineHypotheses).
  std::vector<Pose2> poseHypotheses(Localization* r, std::size_t* from_circle) const;
  // Scores `poses` coarsely into r->hypotheses and refines the best few into r->fit, more
  // while the best would be refused; how many were refined (0: none to refine).
  // `floor_grey`: medianFloorGrey of the frame, for weighEvidence. `*weighed`: whether
  // r->support and r->beyond are already r->fit's (weighed for a runner-up's turn).
  std::size_t fitBest(Localization* r, const std::vector<Pose2>& poses, std::size_t from_circle,
                      double floor_grey, bool* weighed) const;
  // The evidence about r->fit beyond its own points: r->support and r->beyond.
  void weighEvidence(Localization* r, double floor_grey) const;
  // The fitted pose taken or refused by the evidence checks, into r->estimate.
  void judgeFit(Localization* r) const;
  // Whether a clearly seen circle (circle_check_votes) lies on an arc of the model at
  // r.fit's pose (its center within kCircleOnArcM of the arc's); true without one, and
  // where the window of radii is too wide for the check (kCircleCheckMaxTolerance).
  bool circleOnModel(const Localization& r) const;
  // Enough of the fit's points on the field, and enough of those near a line: what
  // judgeFit asks first ("poor model fit" when not).
  bool fieldFits(const ModelFit& fit) const;
  // Whether the camera sees the floor at a robot-frame point clearly: searched (not
  // masked) and, in `frame`, not hidden by a dark object (an MSL robot is black): at
  // least kOccluderGreyShare of `floor_grey`, the searched floor's median grey.
  bool inClearView(const cv::Mat& frame, double floor_grey, const Eigen::Vector2d& p_robot) const;

  Rectifier rectifier_;
  LocalizerOptions options_;
  std::shared_ptr<const NearestLineGrid> grid_;  // never null
  EdgeDetector detector_;
  std::vector<ModelLinePoint> model_points_;
};

}  // namespace omnipitch
