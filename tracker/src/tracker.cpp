#include "omnipitch/tracker/tracker.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"

namespace omnipitch {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The covariance of the twin (-x, -y, theta + pi) of a state with covariance `cov`: x and y
// flip; the heading and the odometry's calibration (in the robot's frame) do not.
Matrix6d twinCovariance(const Matrix6d& cov) {
  Vector6d j;
  j << -1, -1, 1, 1, 1, 1;
  return j.asDiagonal() * cov * j.asDiagonal();
}

// The motion along an axis that counts for its scale, in standard deviations of its noise
// (Tracker::predict).
constexpr double kMotionSigmas = 3.0;

// How fast the odometry's calibration may change: a random walk per square root of a metre
// travelled (tyres wear, the floor changes).
constexpr double kScaleWalkPerSqrtM = 0.002, kDriftWalkRadPerMPerSqrtM = 0.0005;

// The difference measured - predicted as (dx, dy, dtheta), the angle wrapped.
Eigen::Vector3d difference(const Pose2& measured, const Pose2& predicted) {
  return {measured.x() - predicted.x(), measured.y() - predicted.y(),
          wrapAngle(measured.theta - predicted.theta)};
}

}  // namespace

const char* trackStatusText(TrackStatus status) {
  switch (status) {
    case TrackStatus::kInitializing:
      return "initializing";
    case TrackStatus::kTracking:
      return "tracking";
    case TrackStatus::kLost:
      return "lost";
    case TrackStatus::kRelocalized:
      return "relocalized";
  }
  return "unknown";
}

void TrackerOptions::check() const {
  std::ostringstream s;
  const auto positive = [&](const char* name, double v) {
    if (s.str().empty() && !(v > 0 && std::isfinite(v)))
      s << "'" << name << "' = " << v << ": expected > 0";
  };
  const auto non_negative = [&](const char* name, double v) {
    if (s.str().empty() && !(v >= 0 && std::isfinite(v)))
      s << "'" << name << "' = " << v << ": expected >= 0";
  };
  non_negative("odometry_sigma_m_per_m", odometry_sigma_m_per_m);
  non_negative("odometry_sigma_rad_per_rad", odometry_sigma_rad_per_rad);
  non_negative("odometry_sigma_rad_per_m", odometry_sigma_rad_per_m);
  positive("odometry_floor_m", odometry_floor_m);
  positive("odometry_floor_rad", odometry_floor_rad);
  positive("no_odometry_sigma_m", no_odometry_sigma_m);
  positive("no_odometry_sigma_rad", no_odometry_sigma_rad);
  positive("fit_sigma_m", fit_sigma_m);
  positive("fit_sigma_rad", fit_sigma_rad);
  if (s.str().empty() && !(min_inlier_fraction >= 0 && min_inlier_fraction <= 1))
    s << "'min_inlier_fraction' = " << min_inlier_fraction << ": expected [0, 1]";
  positive("gate_mahalanobis", gate_mahalanobis);
  if (s.str().empty() && !(rejected_fit_inflation >= 1 && rejected_fit_inflation <= 100))
    s << "'rejected_fit_inflation' = " << rejected_fit_inflation << ": expected 1 .. 100";
  non_negative("gate_floor_m", gate_floor_m);
  non_negative("gate_floor_rad", gate_floor_rad);
  positive("kidnap_distance_m", kidnap_distance_m);
  positive("heading_evidence_cap", heading_evidence_cap);
  positive("max_log_odds", max_log_odds);
  non_negative("odometry_scale_sigma", odometry_scale_sigma);
  non_negative("odometry_drift_sigma_rad_per_m", odometry_drift_sigma_rad_per_m);
  positive("slip_mahalanobis", slip_mahalanobis);
  if (s.str().empty() && !(exposure_frames >= 0 && exposure_frames <= 1))
    s << "'exposure_frames' = " << exposure_frames << ": expected 0 .. 1";
  non_negative("slip_sigma_m_per_m", slip_sigma_m_per_m);
  if (s.str().empty() && !(odometry_scale_sigma <= 1))
    s << "'odometry_scale_sigma' = " << odometry_scale_sigma << ": expected 0 .. 1";
  if (s.str().empty() && !(half_known_probability > 0.5 && half_known_probability < 1))
    s << "'half_known_probability' = " << half_known_probability << ": expected (0.5, 1)";
  if (s.str().empty() && lost_frames < 1)
    s << "'lost_frames' = " << lost_frames << ": expected >= 1";
  if (s.str().empty() && kidnap_frames < 1)
    s << "'kidnap_frames' = " << kidnap_frames << ": expected >= 1";
  if (s.str().empty() && slip_hold_frames < 1)
    s << "'slip_hold_frames' = " << slip_hold_frames << ": expected >= 1";
  if (s.str().empty() && slip_rollback_frames < 0)
    s << "'slip_rollback_frames' = " << slip_rollback_frames << ": expected >= 0";
  if (!s.str().empty()) throw InputError("tracker option " + s.str());
}

double TrackerOptionField::get(const TrackerOptions& options) const {
  return real != nullptr ? options.*real : static_cast<double>(options.*whole);
}

void TrackerOptionField::set(TrackerOptions& options, double value) const {
  if (real != nullptr) {
    options.*real = value;
    return;
  }
  if (!(std::isfinite(value) && value == std::floor(value) && std::abs(value) < 1e9)) {
    std::ostringstream s;
    s << "tracker option '" << name << "' = " << value << ": expected a whole number";
    throw InputError(s.str());
  }
  options.*whole = static_cast<int>(value);
}

const std::vector<TrackerOptionField>& trackerOptionFields() {
  using T = TrackerOptions;
  // A field added to TrackerOptions is added here too: flags and sweep paths come from this.
  static_assert(sizeof(T) == 23 * sizeof(double) + 4 * sizeof(int),
                "TrackerOptions changed: update trackerOptionFields()");
  const auto real = [](const char* name, const char* unit, const char* help, double T::*field) {
    return TrackerOptionField{name, unit, help, field, nullptr};
  };
  const auto whole = [](const char* name, const char* unit, const char* help, int T::*field) {
    return TrackerOptionField{name, unit, help, nullptr, field};
  };
  static const std::vector<TrackerOptionField> fields = {
      real("odometry_sigma_m_per_m", "m per m",
           "odometry's translation noise, a standard deviation per metre travelled",
           &T::odometry_sigma_m_per_m),
      real("odometry_sigma_rad_per_rad", "rad per rad",
           "odometry's rotation noise per radian turned", &T::odometry_sigma_rad_per_rad),
      real("odometry_sigma_rad_per_m", "rad per m",
           "odometry's rotation noise per metre travelled (slip)", &T::odometry_sigma_rad_per_m),
      real("odometry_floor_m", "m", "odometry's translation noise per frame, at least",
           &T::odometry_floor_m),
      real("odometry_floor_rad", "rad", "odometry's rotation noise per frame, at least",
           &T::odometry_floor_rad),
      real("no_odometry_sigma_m", "m",
           "without odometry: how far the robot may have moved since the last frame",
           &T::no_odometry_sigma_m),
      real("no_odometry_sigma_rad", "rad",
           "without odometry: how far it may have turned since the last frame",
           &T::no_odometry_sigma_rad),
      real("fit_sigma_m", "m",
           "the model fit's position as a measurement, along the best-pinned direction",
           &T::fit_sigma_m),
      real("fit_sigma_rad", "rad", "the model fit's heading as a measurement", &T::fit_sigma_rad),
      real("min_inlier_fraction", "share 0..1",
           "a fit is taken when this share of its points on the field lie near a line",
           &T::min_inlier_fraction),
      real("gate_mahalanobis", "squared Mahalanobis distance, 3 degrees of freedom",
           "a fit is taken within this distance of the prediction (16.3: 99.9 %)",
           &T::gate_mahalanobis),
      real("gate_floor_m", "m", "or within this distance of the prediction's position",
           &T::gate_floor_m),
      real("gate_floor_rad", "rad", "and this of its heading", &T::gate_floor_rad),
      real("rejected_fit_inflation", "factor 1..100",
           "a good fit outside the gate grows the covariance by this", &T::rejected_fit_inflation),
      whole("lost_frames", "frames", "frames without a correction until the status is lost",
            &T::lost_frames),
      whole("kidnap_frames", "frames",
            "frames in a row the localizer must see the robot elsewhere to restart there",
            &T::kidnap_frames),
      real("kidnap_distance_m", "m", "elsewhere: this far from the pose and from its twin",
           &T::kidnap_distance_m),
      real("heading_evidence_cap", "log-odds",
           "a heading reading moves the half's belief by at most this", &T::heading_evidence_cap),
      real("max_log_odds", "log-odds", "the half's belief is held within this", &T::max_log_odds),
      real("half_known_probability", "probability 0.5..1",
           "the half is known when the pose is the robot's with this probability or more",
           &T::half_known_probability),
      real("odometry_scale_sigma", "factor",
           "the odometry's scale along x and y, estimated from the lines from 1 with this "
           "standard deviation (0: not estimated)",
           &T::odometry_scale_sigma),
      real("odometry_drift_sigma_rad_per_m", "rad per m",
           "the heading's drift per metre, estimated from 0 with this standard deviation (0: "
           "not estimated)",
           &T::odometry_drift_sigma_rad_per_m),
      real("slip_mahalanobis", "squared Mahalanobis distance, 3 degrees of freedom",
           "a good fit this far from the prediction is a slip (5: 83 %): it corrects the "
           "pose, not the calibration",
           &T::slip_mahalanobis),
      real("slip_sigma_m_per_m", "m per m",
           "a slip's predictions: translation noise per metre, at least", &T::slip_sigma_m_per_m),
      whole("slip_hold_frames", "frames",
            "a slip lasts this many frames from the last fit that said so (1: that frame alone)",
            &T::slip_hold_frames),
      whole("slip_rollback_frames", "frames",
            "what the calibration learned in this many frames before a slip was seen is undone",
            &T::slip_rollback_frames),
      real("exposure_frames", "frame intervals 0..1",
           "the shutter's open time times the frame rate: the fit at the prediction is made "
           "from the exposure's start and end and their middle taken (0: an instant)",
           &T::exposure_frames),
  };
  return fields;
}

Tracker::Tracker(const Localizer& localizer, TrackerOptions options, StartHalf start_half)
    : localizer_(localizer), options_(std::move(options)), start_half_(start_half) {
  options_.check();
  const double s = options_.odometry_scale_sigma, d = options_.odometry_drift_sigma_rad_per_m;
  cov_.bottomRightCorner<3, 3>() = Eigen::Vector3d(s * s, s * s, d * d).asDiagonal();
}

Tracker::Tracker(const Localizer& localizer, const Pose2& initial, TrackerOptions options)
    : Tracker(localizer, std::move(options), StartHalf::kOwn) {
  restart(initial, options_.max_log_odds);
}

void Tracker::restart(const Pose2& pose, double log_odds) {
  started_ = true;
  pose_ = Pose2(pose.x(), pose.y(), wrapAngle(pose.theta));
  // Twice the fit's standard deviation: a fresh pose is less sure than a tracked one.
  const double sm = 2 * options_.fit_sigma_m, sr = 2 * options_.fit_sigma_rad;
  // The pose afresh; the odometry's calibration is the same wheels' (a kidnap carries the
  // robot, it does not change them).
  cov_.topLeftCorner<3, 3>() = Eigen::Vector3d(sm * sm, sm * sm, sr * sr).asDiagonal();
  cov_.topRightCorner<3, 3>().setZero();
  cov_.bottomLeftCorner<3, 3>().setZero();
  slip_frames_left_ = 0;
  slipping_ = false;
  calibration_history_.clear();
  log_odds_ = std::clamp(log_odds, -options_.max_log_odds, options_.max_log_odds);
  frames_uncorrected_ = 0;
  frames_elsewhere_ = 0;
}

void Tracker::predict(const std::optional<Pose2>& odometry) {
  const Pose2 reported = odometry.value_or(Pose2());
  const double distance = reported.t.norm(), turn = std::abs(wrapAngle(reported.theta));
  // The motion the calibrated odometry says.
  const Pose2 d(odometry_k_.x() * reported.x(), odometry_k_.y() * reported.y(),
                reported.theta - odometry_k_.z() * distance);
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  // A scale multiplies the motion the wheels made, not their noise. Along an axis the robot
  // hardly moves on (sideways, for a robot that drives forward) the reported motion is
  // noise, and that noise stays in the pose's error for the many frames the lines take to
  // correct it: a Jacobian of the report correlates the two and learns the scale that
  // shrinks the noise away (no sideways motion at all: y scale 1.05 after 12 m; the classic
  // errors-in-variables bias). So the scale's columns count only motion clearly above the
  // noise the odometry model gives an axis, kMotionSigmas standard deviations (a report of
  // the model's noise alone reaches it in 0.3 % of the frames), and from there on less that
  // threshold's square over the motion, so that the column grows from 0 without a step.
  const double threshold_m = kMotionSigmas * std::max(options_.odometry_floor_m,
                                                      options_.odometry_sigma_m_per_m * distance);
  const auto motion = [&](double m) {
    return std::abs(m) > threshold_m ? m - threshold_m * threshold_m / m : 0.0;
  };
  Matrix6d f = Matrix6d::Identity();
  f(0, 2) = -s * d.x() - c * d.y();
  f(1, 2) = c * d.x() - s * d.y();
  f(0, 3) = c * motion(reported.x());
  f(1, 3) = s * motion(reported.x());
  f(0, 4) = -s * motion(reported.y());
  f(1, 4) = c * motion(reported.y());
  f(2, 5) = -distance;
  motion_ = odometry ? d : Pose2();
  const Pose2 moved = pose_ * d;
  pose_ = Pose2(moved.x(), moved.y(), wrapAngle(moved.theta));
  double sigma_m = options_.no_odometry_sigma_m, sigma_rad = options_.no_odometry_sigma_rad;
  if (odometry) {
    sigma_m = translationSigma(distance, slipping_);
    sigma_rad =
        std::max(options_.odometry_floor_rad, options_.odometry_sigma_rad_per_rad * turn +
                                                  options_.odometry_sigma_rad_per_m * distance);
  }
  // The translation noise is the same along every axis, so the frame it is drawn in does
  // not matter. The calibration walks only where it is estimated.
  const double walk_scale = options_.odometry_scale_sigma > 0 ? kScaleWalkPerSqrtM : 0.0;
  const double walk_drift =
      options_.odometry_drift_sigma_rad_per_m > 0 ? kDriftWalkRadPerMPerSqrtM : 0.0;
  Vector6d q;
  q << sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad,
      walk_scale * walk_scale * distance, walk_scale * walk_scale * distance,
      walk_drift * walk_drift * distance;
  cov_ = f * cov_ * f.transpose();
  cov_.diagonal() += q;
}

double Tracker::translationSigma(double distance_m, bool slip) const {
  const double sigma =
      std::max(options_.odometry_floor_m, options_.odometry_sigma_m_per_m * distance_m);
  return slip ? std::max(sigma, options_.slip_sigma_m_per_m * distance_m) : sigma;
}

void Tracker::beginSlip(double distance_m) {
  if (options_.slip_rollback_frames > 0 && !calibration_history_.empty()) {
    // The calibration before the slip's first frames, and no correlation of the pose with
    // it: what correlation there is, those frames built.
    odometry_k_ = calibration_history_.front().k;
    cov_.bottomRightCorner<3, 3>() = calibration_history_.front().cov;
    cov_.topRightCorner<3, 3>().setZero();
    cov_.bottomLeftCorner<3, 3>().setZero();
  }
  // This frame's prediction as a slip's would have been: its fit moves the pose all the
  // way, instead of a part of it that the next prediction then starts from.
  const double normal = translationSigma(distance_m, false);
  const double slip = translationSigma(distance_m, true);
  cov_(0, 0) += slip * slip - normal * normal;
  cov_(1, 1) += slip * slip - normal * normal;
}

Eigen::Matrix3d Tracker::measurementCovariance(const ModelFit& fit) const {
  constexpr double kMinRatio = 1e-4;  // a direction 100 times less sure than the best, at most
  const double sm2 = options_.fit_sigma_m * options_.fit_sigma_m;
  Eigen::Matrix3d r =
      Eigen::Vector3d(sm2, sm2, options_.fit_sigma_rad * options_.fit_sigma_rad).asDiagonal();
  const Eigen::Matrix3d& info = fit.information;
  if (!(info(2, 2) > 0)) return r;
  // The position's information with the heading marginalized out, and its directions.
  const Eigen::Matrix2d xy = info.topLeftCorner<2, 2>() - info.topRightCorner<2, 1>() *
                                                              info.bottomLeftCorner<1, 2>() /
                                                              info(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(xy);
  const double best = eig.eigenvalues().maxCoeff();
  if (!(best > 0) || eig.info() != Eigen::Success) return r;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d v = eig.eigenvectors().col(k);
    cov += sm2 / std::max(eig.eigenvalues()(k) / best, kMinRatio) * v * v.transpose();
  }
  r.topLeftCorner<2, 2>() = cov;
  return r;
}

double Tracker::mahalanobis(const Pose2& measured, const Eigen::Matrix3d& r) const {
  const Eigen::Vector3d y = difference(measured, pose_);
  return y.dot((cov_.topLeftCorner<3, 3>() + r).ldlt().solve(y));
}

bool Tracker::withinGate(const Pose2& measured, const Eigen::Matrix3d& r) const {
  const Eigen::Vector3d y = difference(measured, pose_);
  if (y.head<2>().norm() <= options_.gate_floor_m && std::abs(y.z()) <= options_.gate_floor_rad)
    return true;
  return mahalanobis(measured, r) <= options_.gate_mahalanobis;
}

void Tracker::correct(const Pose2& measured, const Eigen::Matrix3d& r, bool calibrate) {
  // The measurement is the pose: H = [I 0].
  Eigen::Matrix<double, 6, 3> k = cov_.leftCols<3>() * (cov_.topLeftCorner<3, 3>() + r).inverse();
  if (!calibrate) k.bottomRows<3>().setZero();  // the calibration left as it is
  const Vector6d x = k * difference(measured, pose_);
  pose_ = Pose2(pose_.x() + x(0), pose_.y() + x(1), wrapAngle(pose_.theta + x(2)));
  odometry_k_ += x.tail<3>();
  // Joseph's form: right for the gain with rows left out too.
  Matrix6d ikh = Matrix6d::Identity();
  ikh.leftCols<3>() -= k;
  const Matrix6d p = ikh * cov_ * ikh.transpose() + k * r * k.transpose();
  cov_ = 0.5 * (p + p.transpose());
  frames_uncorrected_ = 0;
}

void Tracker::weighHalf(const HeadingReading& heading) {
  const double a = wrapAngle(pose_.theta - heading.theta_rad) / heading.sigma_rad;
  const double b = wrapAngle(pose_.theta + M_PI - heading.theta_rad) / heading.sigma_rad;
  const double evidence = std::clamp(0.5 * (b * b - a * a), -options_.heading_evidence_cap,
                                     options_.heading_evidence_cap);
  log_odds_ = std::clamp(log_odds_ + evidence, -options_.max_log_odds, options_.max_log_odds);
  if (log_odds_ < 0) {  // T(P) is now the more probable: it becomes P
    pose_ = pose_.centerTwin();
    cov_ = twinCovariance(cov_);
    log_odds_ = -log_odds_;
  }
}

TrackResult Tracker::result(TrackStatus status) const {
  TrackResult out;
  out.status = status;
  out.ok = started_;
  if (!started_) return out;
  out.field_from_robot = pose_;
  out.covariance = cov_.topLeftCorner<3, 3>();
  out.odometry_scale = Eigen::Vector2d(1.0 / odometry_k_.x(), 1.0 / odometry_k_.y());
  out.odometry_drift_rad_per_m = odometry_k_.z();
  out.slipping = slipping_;
  const double p = 1.0 / (1.0 + std::exp(-log_odds_));
  out.hypotheses = {{pose_, p}, {pose_.centerTwin(), 1.0 - p}};
  out.half_known = p >= options_.half_known_probability;
  return out;
}

bool Tracker::goodFit(const ModelFit& f) const {
  return f.on_field >= localizer_.options().min_points_on_field &&
         f.on_field_inlier_fraction >= options_.min_inlier_fraction;
}

ModelFit Tracker::fitAtPrediction(const std::vector<Eigen::Vector2d>& points) const {
  const ModelFitOptions& fit = localizer_.options().fit;
  const double h = options_.exposure_frames / 2;
  const bool moved = motion_.t.squaredNorm() > 0 || motion_.theta != 0;
  if (h > 0 && moved) {
    // The motion from the exposure's middle (the frame's instant) to its end: that share of
    // the frame's motion.
    const Pose2 half(h * motion_.x(), h * motion_.y(), h * motion_.theta);
    const ModelFit start = fitFieldModel(points, localizer_.grid(), pose_ * half.inverse(), fit);
    const ModelFit end = fitFieldModel(points, localizer_.grid(), pose_ * half, fit);
    if (goodFit(start) && goodFit(end)) {
      // The better fit's evidence, at the middle of the two poses.
      ModelFit middle =
          start.on_field_inlier_fraction >= end.on_field_inlier_fraction ? start : end;
      middle.field_from_robot = interpolate(start.field_from_robot, end.field_from_robot, 0.5);
      return middle;
    }
  }
  return fitFieldModel(points, localizer_.grid(), pose_, fit);
}

void Tracker::follow(Localization* observation, const std::optional<Pose2>& odometry, Step* step) {
  const LocalizerOptions& lo = localizer_.options();
  if (options_.slip_rollback_frames > 0) {
    calibration_history_.push_back({odometry_k_, cov_.bottomRightCorner<3, 3>()});
    const auto kept = static_cast<std::size_t>(options_.slip_rollback_frames) + 1;
    if (calibration_history_.size() > kept) calibration_history_.pop_front();
  }
  predict(odometry);
  // Lines through or near the robot that lie on a line at the prediction count too; a
  // copy, so that the localizer below starts from what the noise filter kept.
  HoughSegments seen = observation->hough;
  if (lo.model_fit && lo.near_lines) admitNearLines(&seen, localizer_.grid(), pose_, lo.fit);
  const std::vector<Eigen::Vector2d> points = samplePoints(seen.kept, lo.fit.sample_step_m);
  const ModelFit at_prediction = fitAtPrediction(points);
  const Eigen::Matrix3d r_prediction = measurementCovariance(at_prediction);
  const bool good = goodFit(at_prediction);
  // The wheels and the lines disagree beyond the noise: a slip, beginning or going on.
  const bool slip =
      good && mahalanobis(at_prediction.field_from_robot, r_prediction) > options_.slip_mahalanobis;
  if (slip && !slipping_ && odometry) beginSlip(odometry->t.norm());
  if (slip) slip_frames_left_ = options_.slip_hold_frames;
  const bool in_slip = slip_frames_left_ > 0;
  if (good && withinGate(at_prediction.field_from_robot, r_prediction)) {
    correct(at_prediction.field_from_robot, r_prediction, /*calibrate=*/!in_slip);
    step->fit = at_prediction;
    step->corrected = true;
  } else if (good) {
    // The pose's uncertainty grows, and with it its correlation with the calibration.
    Vector6d grow = Vector6d::Ones();
    grow.head<3>().setConstant(std::sqrt(options_.rejected_fit_inflation));
    cov_ = grow.asDiagonal() * cov_ * grow.asDiagonal();
  }
  slipping_ = in_slip;
  if (slip_frames_left_ > 0) --slip_frames_left_;
  // While the localizer has seen the robot elsewhere, it looks again every frame.
  if (!step->corrected || frames_elsewhere_ > 0) lookAgain(observation, at_prediction, step);
  if (!step->corrected) {
    ++frames_uncorrected_;
    if (frames_uncorrected_ >= options_.lost_frames) step->status = TrackStatus::kLost;
  }
}

void Tracker::lookAgain(Localization* observation, const ModelFit& at_prediction, Step* step) {
  const auto s0 = Clock::now();
  localizer_.solve(observation);
  step->solve_ms = msSince(s0);
  step->solved = true;
  const PoseEstimate& e = observation->estimate;
  // Of the localizer's pair, the pose nearer the prediction.
  const Pose2 candidate =
      !e.ok || (e.field_from_robot.t - pose_.t).norm() <= (e.twin.t - pose_.t).norm()
          ? e.field_from_robot
          : e.twin;
  const bool better = !step->corrected || observation->fit.on_field_inlier_fraction >
                                              at_prediction.on_field_inlier_fraction;
  // The twin's position information is the pose's (both axes flip).
  const Eigen::Matrix3d r_candidate = measurementCovariance(observation->fit);
  if (e.ok && !step->corrected && withinGate(candidate, r_candidate)) {
    correct(candidate, r_candidate);
    step->fit = observation->fit;
    step->corrected = true;
    frames_elsewhere_ = 0;
  } else if (e.ok && better && (candidate.t - pose_.t).norm() > options_.kidnap_distance_m) {
    ++frames_elsewhere_;
  } else {
    frames_elsewhere_ = 0;
  }
  const bool kidnapped = frames_elsewhere_ >= options_.kidnap_frames;
  const bool lost = !step->corrected && frames_uncorrected_ + 1 >= options_.lost_frames;
  if (e.ok && (kidnapped || lost)) {
    // Seen elsewhere `kidnap_frames` times running: carried, its half unknown again.
    // Lost: only blind for a while; the odometry kept the half, so the belief stays.
    restart(candidate, kidnapped ? 0.0 : log_odds_);
    step->fit = observation->fit;
    step->status = TrackStatus::kRelocalized;
    step->corrected = true;
  }
}

void Tracker::start(Localization* observation, Step* step) {
  const auto s0 = Clock::now();
  localizer_.solve(observation);
  step->solve_ms = msSince(s0);
  step->solved = true;
  const PoseEstimate& e = observation->estimate;
  if (!e.ok) {
    step->status = TrackStatus::kInitializing;
    return;
  }
  if (start_half_ == StartHalf::kOwn) {
    restart(e.field_from_robot.x() <= 0 ? e.field_from_robot : e.twin, options_.max_log_odds);
  } else {
    restart(e.field_from_robot, 0.0);
  }
  step->fit = observation->fit;
  step->corrected = true;
}

TrackResult Tracker::track(const cv::Mat& frame, const std::optional<Pose2>& odometry,
                           const std::optional<HeadingReading>& heading) {
  if (heading && !(heading->sigma_rad > 0 && std::isfinite(heading->theta_rad)))
    throw InputError("heading reading: expected a finite heading and sigma > 0");
  Localization observation = localizer_.observe(frame);
  const auto t0 = Clock::now();
  Step step;
  if (started_)
    follow(&observation, odometry, &step);
  else
    start(&observation, &step);
  if (heading && started_) weighHalf(*heading);
  TrackResult out = result(step.status);
  out.corrected = step.corrected;
  out.solved = step.solved;
  out.fit = step.fit;
  out.track_ms = msSince(t0) - step.solve_ms;
  out.observation = std::move(observation);
  return out;
}

}  // namespace omnipitch
