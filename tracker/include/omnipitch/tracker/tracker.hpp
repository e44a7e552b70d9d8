#pragma once
// Localization over time: one pose every frame from the single-frame localizer's stages,
// the robot's odometry and, when it has one, an absolute heading sensor.
//
// The field is symmetric about its center spot, so a pose P and its twin T(P) = (-x, -y,
// theta + pi) see the same lines. The tracker therefore holds one pose pair: it tracks P
// with an extended Kalman filter (state x, y, theta in the field frame, and the odometry's
// calibration: factors on its reported x and y motion and its heading drift per metre,
// which the lines' corrections estimate through their correlation with the pose) and
// carries a belief in which of P and T(P) is the robot's, as log-odds. Per frame:
//   1. predict: P composed with the calibrated odometry (robot frame motion since the last
//      frame), its covariance grown with the distance and the turn, and more after a slip;
//   2. observe: the localizer's stages 1-5 (Canny to the noise filter) on the frame;
//   3. correct: the model fit (Lauer, Lange and Riedmiller's fit of line points to the
//      field model) started at the prediction, on every kept segment: no circle needed.
//      A fit with enough points on the field, enough of them near a line and within the
//      gate of the prediction is the measurement, its covariance shaped by how well the
//      lines seen pin each direction down (along a lone line, not at all). T(P)'s fit is
//      T of P's, so one fit serves the pair. A fit far from the prediction says the wheels
//      slip: for the slip's frames the fits correct the pose, not the calibration, the
//      predictions are wide, and what the calibration learned just before is undone;
//   4. the half: a heading reading moves the log-odds by how much better it matches P's
//      heading than T(P)'s (capped per frame, so that one bad reading cannot flip it);
//      without one, nothing moves it: continuity from a known start keeps the half;
//   5. recover: when the fit at the prediction fails, the localizer's remaining stages run
//      on the same observation (no second Canny). Its pose, if it agrees with the track,
//      corrects it; if it lies far from both P and T(P) for `kidnap_frames` frames in a
//      row, the robot was carried: the track restarts there (status relocalized). After
//      `lost_frames` frames without a correction the status is lost; the pose goes on by
//      odometry alone.
// A robot carried onto its twin pose (the mirrored kidnap) sees the same image; only the
// heading sensor can tell, through step 4.
//
// Depends on the localizer, field and mirror; never on the renderer.

#include <Eigen/Core>

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/localizer.hpp"

namespace omnipitch {

enum class TrackStatus {
  kInitializing,  // no pose yet: the localizer has found none since the start
  kTracking,      // corrected by the field's lines within the last `lost_frames` frames
  kLost,          // not corrected for `lost_frames` frames: odometry alone
  kRelocalized,   // this frame the track restarted at the localizer's pose
};
/// "initializing", "tracking", "lost", "relocalized".
const char* trackStatusText(TrackStatus status);

/// Where the robot starts, when it is known.
enum class StartHalf {
  kAny,  // either half: the pose pair is held undecided until a heading reading decides
  kOwn,  // its own half, x < 0 (a robot placed for kick-off)
};

/// An absolute heading (e.g. a compass or an IMU's integrated yaw aligned once), radians.
struct HeadingReading {
  double theta_rad = 0.0;
  double sigma_rad = 0.0;  // its standard deviation, > 0
};

struct TrackerOptions {
  // Odometry noise, per frame: a standard deviation growing with the motion.
  double odometry_sigma_m_per_m = 0.05;      // translation, per metre travelled
  double odometry_sigma_rad_per_rad = 0.05;  // rotation, per radian turned
  double odometry_sigma_rad_per_m = 0.05;    // rotation, per metre travelled (slip)
  double odometry_floor_m = 0.003, odometry_floor_rad = 0.002;  // at least this, per frame
  // Without odometry the robot may have moved this much since the last frame (a random walk).
  double no_odometry_sigma_m = 0.15, no_odometry_sigma_rad = 0.15;
  // The model fit's pose as a measurement: its standard deviation along the direction the
  // lines seen pin down best; along a weaker one it grows with the square root of the
  // ratio of the fit's information (lines of one direction alone: up to 100 times).
  double fit_sigma_m = 0.03, fit_sigma_rad = 0.01;
  // A fit is taken when its points on the field (at least the localizer's
  // min_points_on_field) are near a line at this share or more...
  double min_inlier_fraction = 0.6;
  // ...and its pose lies within this Mahalanobis distance of the prediction (3 degrees of
  // freedom: 16.3 is the 99.9 % quantile) or within `gate_floor_m` and `gate_floor_rad`.
  double gate_mahalanobis = 16.3;
  double gate_floor_m = 0.15, gate_floor_rad = 0.05;
  // A good fit outside the gate says the prediction is less sure than the odometry model
  // claims (slipping wheels): the covariance grows by this factor, so that the gate opens
  // over a few frames.
  double rejected_fit_inflation = 4.0;
  // Recovery.
  int lost_frames = 15;            // frames without a correction until the status is lost
  int kidnap_frames = 3;           // frames in a row the localizer must see the robot elsewhere
  double kidnap_distance_m = 1.0;  // elsewhere: this far from both P and T(P)
  // The half's belief: log-odds of P against T(P), each heading reading moving it by at
  // most `heading_evidence_cap`, and its magnitude held to `max_log_odds` so that the
  // evidence of a mirrored kidnap turns it within a few frames.
  double heading_evidence_cap = 2.0;
  double max_log_odds = 10.0;
  // The half is known when the pose, not its twin, is the robot's with this probability or
  // more (0.9: log-odds 2.2); after a kidnap without a heading reading it is 0.5, unknown.
  double half_known_probability = 0.9;
  // The odometry calibrated by the lines: the filter also estimates the factors that turn
  // the reported motion along the robot's x and y into the true one, and the heading's drift
  // per metre, starting from 1, 1 and 0 with these standard deviations (0: not estimated).
  double odometry_scale_sigma = 0.1;
  double odometry_drift_sigma_rad_per_m = 0.01;
  // A slip: a good fit this far from the prediction (squared Mahalanobis distance, 3
  // degrees of freedom: 5 is the 83 % quantile, 11.3 the 99 %) says the wheels and the lines
  // disagree. A slip's predictions take at least this translation noise per metre reported
  // (2: the lines, not the wheels, say where the robot went), and its fits correct the pose
  // but not the odometry's calibration. Chosen on the tracking scenes (docs/tracker.md):
  // lower thresholds cut bad_odometry's slips, and cost match_like.
  double slip_mahalanobis = 5.0;
  double slip_sigma_m_per_m = 2.0;
  // A slip lasts: this many frames from the last fit that said so (1: that frame alone)
  // are the slip's, and so is the prediction after each. Wheels slip for a second or so, and
  // only one fit in a few says so (a slip's prediction is wide, so the next fit agrees
  // with it); the frames between, calibrating, learned the slip (scenes/tracking/
  // other_path.json: a slip of 1 s took its y scale from 0.911 to 0.917 with 1).
  int slip_hold_frames = 16;
  // The fit that first says slip comes a frame or two after the wheels began to: what the
  // calibration learned in this many frames before it is undone (0: nothing is).
  int slip_rollback_frames = 2;
  // The shutter's open time as a share of the frame interval (exposure time times frame
  // rate, 0 .. 1; 0: an instant). A frame taken while the robot turns fast is smeared: a
  // line's image becomes a band whose two edges are the line at the exposure's start and
  // at its end, and a fit from the prediction settles on the edges of one of them, half
  // the exposure's turn off (scenes/tracking/fast_turns.json: 2 degrees, at 360 deg/s and
  // 10 ms). With an exposure the fit at the prediction starts from the poses the motion
  // reaches at the exposure's start and end, and their fits' middle is the measurement.
  double exposure_frames = 0.0;

  void check() const;
};

/// A TrackerOptions field as a team sets it: `track --NAME` (its underscores as dashes), the
/// sweep path `tracker.NAME`, and `eval --track`'s options through a sweep.
struct TrackerOptionField {
  std::string name, unit, help;
  double TrackerOptions::*real = nullptr;
  int TrackerOptions::*whole = nullptr;  // one of the two

  double get(const TrackerOptions& options) const;
  /// Sets it; a whole-number field refuses a fraction (InputError naming `name`). The range
  /// is TrackerOptions::check()'s.
  void set(TrackerOptions& options, double value) const;
};
/// Every field of TrackerOptions, in the order the struct declares them.
const std::vector<TrackerOptionField>& trackerOptionFields();

/// One pose the tracker holds, with the probability that it is the robot's.
struct TrackHypothesis {
  Pose2 field_from_robot;
  double probability = 0.0;
};

struct TrackResult {
  TrackStatus status = TrackStatus::kInitializing;
  bool ok = false;            // a pose (every status but initializing)
  Pose2 field_from_robot;     // the more probable of the pair
  Eigen::Matrix3d covariance  // of (x, y, theta) in m^2, m rad, rad^2
      = Eigen::Matrix3d::Zero();
  std::vector<TrackHypothesis> hypotheses;  // the pair, the chosen one first
  // The chosen one's probability is half_known_probability or more: the tracker knows the
  // half (a known start kept, or a heading sensor's evidence), rather than guessing it.
  bool half_known = false;
  // The odometry as the lines calibrate it: the wheels report this many times the true
  // motion along the robot's x and y, and a heading that drifts this much per metre.
  Eigen::Vector2d odometry_scale{1.0, 1.0};
  double odometry_drift_rad_per_m = 0.0;
  bool slipping = false;     // a slip's frame: a fit said so within slip_hold_frames
  bool corrected = false;    // the field's lines corrected the pose this frame
  bool solved = false;       // the single-frame localizer's remaining stages ran
  ModelFit fit;              // of the correction, when there was one
  Localization observation;  // the localizer's stages on this frame
  double track_ms = 0.0;     // prediction, fit, update (after the observation's stages)
};

class Tracker {
 public:
  /// `localizer`: its stages observe the frames (it must outlive the tracker).
  explicit Tracker(const Localizer& localizer, TrackerOptions options = {},
                   StartHalf start_half = StartHalf::kOwn);
  /// Starts from a known pose (e.g. the kick-off position), its half decided.
  Tracker(const Localizer& localizer, const Pose2& initial, TrackerOptions options = {});

  /// One frame. `odometry`: robot_before_from_robot_now, the motion since the previous
  /// frame in the robot frame of the previous frame; nullopt when there is none.
  TrackResult track(const cv::Mat& frame, const std::optional<Pose2>& odometry,
                    const std::optional<HeadingReading>& heading = std::nullopt);

 private:
  // What a frame did to the track, for its TrackResult.
  struct Step {
    TrackStatus status = TrackStatus::kTracking;
    bool corrected = false, solved = false;
    ModelFit fit;
    double solve_ms = 0.0;  // the localizer's remaining stages, not the tracker's own time
  };
  // A track running: predicted, corrected by the lines at the prediction, else (and while
  // the robot was seen elsewhere) by the localizer's pose; lost or kidnapped.
  void follow(Localization* observation, const std::optional<Pose2>& odometry, Step* step);
  // The localizer's remaining stages on `observation`, its pose as a correction, a kidnap
  // counted, a restart.
  void lookAgain(Localization* observation, const ModelFit& at_prediction, Step* step);
  // No track yet: the localizer's pose starts one, on the start half.
  void start(Localization* observation, Step* step);
  bool goodFit(const ModelFit& fit) const;
  // The model fit of `points` at the prediction; with an exposure (exposure_frames) and the
  // last prediction's motion (motion_), the middle of the fits from the exposure's start
  // and end where both are good.
  ModelFit fitAtPrediction(const std::vector<Eigen::Vector2d>& points) const;
  void predict(const std::optional<Pose2>& odometry);
  // The covariance of a fit's pose as a measurement (see fit_sigma_m).
  Eigen::Matrix3d measurementCovariance(const ModelFit& fit) const;
  // The Kalman update with `measured` (a pose of P's half) of covariance `r`; the
  // odometry's calibration too unless `calibrate` is false (a slip).
  void correct(const Pose2& measured, const Eigen::Matrix3d& r, bool calibrate = true);
  // The squared Mahalanobis distance of `measured` from the prediction.
  double mahalanobis(const Pose2& measured, const Eigen::Matrix3d& r) const;
  // Whether `measured` is within the gate of the prediction.
  bool withinGate(const Pose2& measured, const Eigen::Matrix3d& r) const;
  // The translation noise of a prediction over `distance_m` reported, in a slip or not.
  double translationSigma(double distance_m, bool slip) const;
  // A slip begins at this frame, whose odometry reported `distance_m`: the calibration as it
  // was slip_rollback_frames frames ago, and this prediction as wide as a slip's.
  void beginSlip(double distance_m);
  // Restarts the track at the localizer's pair.
  void restart(const Pose2& pose, double log_odds);
  void weighHalf(const HeadingReading& heading);
  TrackResult result(TrackStatus status) const;

  const Localizer& localizer_;
  TrackerOptions options_;
  StartHalf start_half_;
  bool started_ = false;
  Pose2 pose_;    // P
  Pose2 motion_;  // the last prediction's motion, calibrated (none without odometry)
  // The odometry's calibration: factors on the reported x and y motion, and the heading's
  // drift per metre reported (subtracted).
  Eigen::Vector3d odometry_k_{1.0, 1.0, 0.0};
  Eigen::Matrix<double, 6, 6> cov_ =  // of (x, y, theta, k_x, k_y, drift)
      Eigen::Matrix<double, 6, 6>::Zero();
  // The frames of the slip still to come, this one included (slip_hold_frames), and whether
  // the last frame was a slip's (then this prediction took the slip's noise).
  int slip_frames_left_ = 0;
  bool slipping_ = false;
  // The calibration (odometry_k_ and its covariance) before each of the last
  // slip_rollback_frames + 1 predictions, the oldest first.
  struct Calibration {
    Eigen::Vector3d k;
    Eigen::Matrix3d cov;
  };
  std::deque<Calibration> calibration_history_;
  double log_odds_ = 0.0;  // of P against T(P)
  int frames_uncorrected_ = 0;
  int frames_elsewhere_ = 0;
};

}  // namespace omnipitch
