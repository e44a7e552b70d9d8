#include "omnipitch/calib/refine.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/mirror/radial_model.hpp"

namespace omnipitch {

void RefineOptions::check() const {
  const auto bad = [](const std::string& what) { throw InputError("refine: " + what); };
  if (!fit_center && !fit_radial && !fit_tilt)
    bad("nothing to fit (neither the center, the polynomial nor the tilt)");
  if (!(viewpoint_height_m >= 0) || !std::isfinite(viewpoint_height_m))
    bad("viewpoint_height_m must be >= 0, got " + std::to_string(viewpoint_height_m));
  if (gates_px.empty()) bad("gates_px is empty");
  for (std::size_t i = 0; i < gates_px.size(); ++i) {
    if (!(gates_px[i] > 0) || !std::isfinite(gates_px[i]) ||
        (i > 0 && gates_px[i] > gates_px[i - 1]))
      bad("gates_px must be positive and narrowing, got " + std::to_string(gates_px[i]) + " at " +
          std::to_string(i));
  }
  if (!(loss_scale_px > 0) || !std::isfinite(loss_scale_px))
    bad("loss_scale_px must be positive, got " + std::to_string(loss_scale_px));
  if (max_steps < 1 || max_steps > 1000)
    bad("max_steps must be in [1, 1000], got " + std::to_string(max_steps));
  if (!(tolerance_px > 0) || !std::isfinite(tolerance_px))
    bad("tolerance_px must be positive, got " + std::to_string(tolerance_px));
  if (!(prior_step_px >= 0.5) || !std::isfinite(prior_step_px))
    bad("prior_step_px must be 0.5 or more, got " + std::to_string(prior_step_px));
  if (centerline_gates < 0 || centerline_gates >= static_cast<int>(gates_px.size()))
    bad("centerline_gates must be in [0, " + std::to_string(gates_px.size()) + "), got " +
        std::to_string(centerline_gates));
  if (rounds < 1 || rounds > 10) bad("rounds must be in [1, 10], got " + std::to_string(rounds));
  if (max_pixels_per_frame < 100)
    bad("max_pixels_per_frame must be 100 or more, got " + std::to_string(max_pixels_per_frame));
}

namespace {

constexpr int kMinPixelsPerFrame = 20;

// D(rho) and dD/drho for coefficients in rho / scale.
struct Radial {
  double value = 0, slope = 0;
};

Radial radialAt(const Eigen::VectorXd& c, double scale, double rho) {
  const RadialValue<double> r = radialPolynomial(c, rho / scale);
  return {r.value, r.slope / scale};
}

struct State {
  double spread_px = 1.0;  // s of the edge model, pixels (refine.hpp)
  Eigen::Vector2d center;
  Eigen::VectorXd coeffs;
  Eigen::Vector2d tilt{0, 0};  // about x, about y (radians)
  std::vector<Pose2> poses;

  static State at(const RadialCalibration& c, double spread_px, std::vector<Pose2> poses) {
    const Eigen::Vector2d tilt = c.tilt()
                                     ? Eigen::Vector2d(c.tilt()->about_x_rad, c.tilt()->about_y_rad)
                                     : Eigen::Vector2d::Zero();
    return {spread_px, c.center(),
            Eigen::Map<const Eigen::VectorXd>(c.coefficients().data(),
                                              static_cast<Eigen::Index>(c.coefficients().size())),
            tilt, std::move(poses)};
  }
};

// The view tilt's map at the untilted floor point v (mirror/radial_model.hpp).
TiltMap tiltMap(const Eigen::Vector2d& v, double height_m, const Eigen::Vector2d& angles) {
  return omnipitch::tiltMap(v, height_m, angles.x(), angles.y());
}

// One edge pixel at a state: its residual and what its Jacobian row needs.
struct Observation {
  bool valid = false;
  double residual_px = 0;         // (d - e) / sigma
  double abs_m = 0;               // |d - e|
  double distance_m = 0;          // D(rho): the floor distance from the robot
  double sigma = 0;               // metres per pixel along the normal
  double x = 0;                   // rho / scale
  Eigen::Vector2d n_field{0, 0};  // the line's normal towards q, field frame
  Eigen::Vector2d n_robot{0, 0};
  Eigen::Vector2d u{0, 0};  // (p - c) / rho
  Eigen::Vector2d q_robot{0, 0};
  Eigen::Matrix2d floor_per_px;  // d q_robot / d p
  Eigen::Matrix2d dq_dv;         // d q_robot / d (the untilted floor point)
  Eigen::Matrix2d dq_dangles;    // d q_robot / d (the tilt's angles)
  double half_px = 0;            // half the line's width, pixels
};

double truncatedCauchy(double r, double gate, double scale) {
  const double t = std::min(std::abs(r), gate) / scale;
  return 0.5 * scale * scale * std::log1p(t * t);
}

class Problem {
 public:
  Problem(const RadialCalibration& start, const NearestLineGrid& field,
          const std::vector<RefineFrame>& frames, const RefineOptions& o)
      : start_(start),
        field_(field),
        o_(o),
        scale_(start.maxRadiusPx()),
        half_width_m_(0.5 * field.model().lineWidth()) {
    for (const LineElement& e : field.model().elements()) {
      if (const auto* disk = std::get_if<Disk>(&e.shape)) marks_.push_back(disk->center);
    }
    pixels_.resize(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const std::vector<Eigen::Vector2d>& all = frames[f].pixels;
      const std::size_t every =
          (all.size() + static_cast<std::size_t>(o.max_pixels_per_frame) - 1) /
          static_cast<std::size_t>(o.max_pixels_per_frame);
      for (std::size_t i = 0; i < all.size(); i += std::max<std::size_t>(every, 1))
        pixels_[f].push_back(all[i]);
    }
    spread_offset_ = 0;
    center_offset_ = 1;
    coeff_offset_ = center_offset_ + (o.fit_center ? 2 : 0);
    const int coeffs = static_cast<int>(start.coefficients().size());
    tilt_offset_ = coeff_offset_ + (o.fit_radial ? coeffs : 0);
    pose_offset_ = tilt_offset_ + (o.fit_tilt ? 2 : 0);
    height_m_ = start.tilt() ? start.tilt()->viewpoint_height_m
                : o.fit_tilt ? o.viewpoint_height_m
                             : 0.0;
    if (start.tilt()) start_tilt_ = {start.tilt()->about_x_rad, start.tilt()->about_y_rad};
    params_ = pose_offset_ + 3 * static_cast<int>(frames.size());
    start_coeffs_ = Eigen::Map<const Eigen::VectorXd>(start.coefficients().data(), coeffs);
    const Eigen::VectorXd& c0 = start_coeffs_;
    for (double rho = start.minRadiusPx(); rho <= start.maxRadiusPx(); rho += o.prior_step_px) {
      const Radial r = radialAt(c0, scale_, rho);
      prior_.push_back({rho, r.value, std::max(r.slope, 1e-6)});
    }
  }

  int params() const { return params_; }
  double heightM() const { return height_m_; }
  std::size_t frames() const { return pixels_.size(); }
  const std::vector<Eigen::Vector2d>& pixels(std::size_t f) const { return pixels_[f]; }

  // `edges` false: the residual is the distance to the centerline (e = 0), see fitRound.
  Observation observe(const State& s, std::size_t f, const Eigen::Vector2d& p,
                      bool edges = true) const {
    Observation ob;
    const Eigen::Vector2d offset = p - s.center;
    const double rho = offset.norm();
    if (rho < start_.minRadiusPx() || rho > start_.maxRadiusPx() || rho < 1e-9) return ob;
    const Radial rad = radialAt(s.coeffs, scale_, rho);
    if (!(rad.value > 0)) return ob;
    ob.u = offset / rho;
    ob.x = rho / scale_;
    const TiltMap tilted = tiltMap(rad.value * ob.u, height_m_, s.tilt);
    if (!tilted.ok) return ob;
    ob.q_robot = tilted.q;
    ob.dq_dv = tilted.dq_dv;
    ob.dq_dangles = tilted.dq_dangles;
    const Pose2& pose = s.poses[f];
    const Eigen::Vector2d q = pose * ob.q_robot;
    if (!field_.covers(q)) return ob;
    const Eigen::Vector2d nearest = field_.nearestCenterlinePoint(q);
    for (const Eigen::Vector2d& m : marks_) {
      if ((nearest - m).squaredNorm() < 1e-18) return ob;  // a mark's center: no line there
    }
    const double d = (q - nearest).norm();
    if (d < 1e-9) return ob;
    ob.n_field = (q - nearest) / d;
    ob.n_robot = pose.rotation().transpose() * ob.n_field;
    const Eigen::Matrix2d uu = ob.u * ob.u.transpose();
    ob.floor_per_px =
        ob.dq_dv * (rad.slope * uu + (rad.value / rho) * (Eigen::Matrix2d::Identity() - uu));
    // The pixel scale from the start's polynomial and tilt, not the state's: a scale that
    // moved with the fit would let it shrink residuals by stretching D(rho) where the floor
    // is coarse.
    const Radial ref = radialAt(start_coeffs_, scale_, rho);
    const TiltMap ref_tilt = tiltMap(ref.value * ob.u, height_m_, start_tilt_);
    if (!ref_tilt.ok) return ob;
    const Eigen::Matrix2d ref_per_px =
        ref_tilt.dq_dv * (ref.slope * uu + (ref.value / rho) * (Eigen::Matrix2d::Identity() - uu));
    ob.sigma = (ref_per_px.transpose() * ob.n_robot).norm();
    if (!(ob.sigma > 0)) return ob;
    // The paint edge's offset from the centerline where Canny sees both edges.
    ob.half_px = half_width_m_ / ob.sigma;
    const double e_px = std::hypot(ob.half_px, s.spread_px);
    const double e = edges ? e_px * ob.sigma : 0.0;
    ob.residual_px = (d - e) / ob.sigma;
    ob.abs_m = std::abs(d - e);
    ob.distance_m = ob.q_robot.norm();
    ob.valid = true;
    return ob;
  }

  double cost(const State& s, double gate, bool edges) const {
    double total = 0;
    for (std::size_t f = 0; f < pixels_.size(); ++f) {
      for (const Eigen::Vector2d& p : pixels_[f]) {
        const Observation ob = observe(s, f, p, edges);
        if (ob.valid) total += truncatedCauchy(ob.residual_px, gate, o_.loss_scale_px);
      }
    }
    for (const PriorPoint& q : prior_) {
      const double r = priorResidual(s, q), b = growthResidual(s, q);
      total += 0.5 * (r * r + b * b);
    }
    return total;
  }

  // The Gauss-Newton system of the robust loss (iteratively reweighted) at `s`.
  void linearize(const State& s, double gate, bool edges, Eigen::MatrixXd* h,
                 Eigen::VectorXd* g) const {
    h->setZero(params_, params_);
    g->setZero(params_);
    std::vector<std::pair<int, double>> row;
    for (std::size_t f = 0; f < pixels_.size(); ++f) {
      const Pose2& pose = s.poses[f];
      const Eigen::Matrix2d rot = pose.rotation();
      Eigen::Matrix2d rot_dtheta;
      rot_dtheta << -rot(1, 0), -rot(0, 0), rot(0, 0), -rot(1, 0);
      for (const Eigen::Vector2d& p : pixels_[f]) {
        const Observation ob = observe(s, f, p, edges);
        if (!ob.valid || std::abs(ob.residual_px) >= gate) continue;
        const double t = ob.residual_px / o_.loss_scale_px;
        const double w = 1.0 / (1.0 + t * t);
        row.clear();
        if (edges)
          row.emplace_back(spread_offset_, -s.spread_px / std::hypot(ob.half_px, s.spread_px));
        if (o_.fit_center) {
          // d q / d c = -R floor_per_px, so d r / d c = -(floor_per_px^T n_robot) / sigma.
          const Eigen::Vector2d dc = -(ob.floor_per_px.transpose() * ob.n_robot) / ob.sigma;
          row.emplace_back(center_offset_, dc.x());
          row.emplace_back(center_offset_ + 1, dc.y());
        }
        if (o_.fit_radial) {
          const double along = ob.n_robot.dot(ob.dq_dv * ob.u) / ob.sigma;
          double power = 1.0;
          for (Eigen::Index k = 0; k < s.coeffs.size(); ++k) {
            row.emplace_back(coeff_offset_ + static_cast<int>(k), along * power);
            power *= ob.x;
          }
        }
        if (o_.fit_tilt) {
          const Eigen::Vector2d dt = ob.dq_dangles.transpose() * ob.n_robot / ob.sigma;
          row.emplace_back(tilt_offset_, dt.x());
          row.emplace_back(tilt_offset_ + 1, dt.y());
        }
        const int pf = pose_offset_ + 3 * static_cast<int>(f);
        row.emplace_back(pf, ob.n_field.x() / ob.sigma);
        row.emplace_back(pf + 1, ob.n_field.y() / ob.sigma);
        row.emplace_back(pf + 2, ob.n_field.dot(rot_dtheta * ob.q_robot) / ob.sigma);
        accumulate(row, w, ob.residual_px, h, g);
      }
    }
    if (o_.fit_radial) {
      for (const PriorPoint& q : prior_) {
        row.clear();
        double power = 1.0;
        const double x = q.rho / scale_;
        for (Eigen::Index k = 0; k < s.coeffs.size(); ++k) {
          row.emplace_back(coeff_offset_ + static_cast<int>(k), power / q.slope);
          power *= x;
        }
        accumulate(row, 1.0, priorResidual(s, q), h, g);
        const double b = growthResidual(s, q);
        if (b <= 0) continue;
        row.clear();
        power = 1.0;  // x^(k-1)
        for (Eigen::Index k = 1; k < s.coeffs.size(); ++k) {
          row.emplace_back(coeff_offset_ + static_cast<int>(k),
                           -kGrowthWeight * static_cast<double>(k) * power / (scale_ * q.slope));
          power *= x;
        }
        accumulate(row, 1.0, b, h, g);
      }
    }
  }

  State apply(const State& s, const Eigen::VectorXd& delta) const {
    State out = s;
    out.spread_px += delta[spread_offset_];
    if (o_.fit_center) out.center += delta.segment<2>(center_offset_);
    if (o_.fit_radial) out.coeffs += delta.segment(coeff_offset_, s.coeffs.size());
    if (o_.fit_tilt) out.tilt += delta.segment<2>(tilt_offset_);
    for (std::size_t f = 0; f < out.poses.size(); ++f) {
      const int pf = pose_offset_ + 3 * static_cast<int>(f);
      out.poses[f].t += delta.segment<2>(pf);
      out.poses[f].theta += delta[pf + 2];
    }
    return out;
  }

  // How far a step moves the calibration, in pixels: the center, and D(rho) at the prior's
  // radii over the start's slope there.
  double calibrationMovePx(const Eigen::VectorXd& delta) const {
    double move = o_.fit_center ? delta.segment<2>(center_offset_).norm() : 0.0;
    if (o_.fit_radial) {
      const Eigen::VectorXd dc = delta.segment(coeff_offset_, tilt_offset_ - coeff_offset_);
      for (const PriorPoint& q : prior_)
        move = std::max(move, std::abs(radialAt(dc, scale_, q.rho).value) / q.slope);
    }
    return move;
  }

  // The largest pose change of a step: translation (metres) and rotation (radians, the
  // tilt's angles too).
  std::pair<double, double> poseMove(const Eigen::VectorXd& delta) const {
    double t = 0, r = o_.fit_tilt ? delta.segment<2>(tilt_offset_).cwiseAbs().maxCoeff() : 0.0;
    for (std::size_t f = 0; f < pixels_.size(); ++f) {
      const int pf = pose_offset_ + 3 * static_cast<int>(f);
      t = std::max(t, delta.segment<2>(pf).norm());
      r = std::max(r, std::abs(delta[pf + 2]));
    }
    return {t, r};
  }

 private:
  struct PriorPoint {
    double rho, value, slope;  // the start's D and dD/drho at rho
  };

  double priorResidual(const State& s, const PriorPoint& q) const {
    return (radialAt(s.coeffs, scale_, q.rho).value - q.value) / q.slope;
  }

  // A barrier that keeps D growing: where its slope falls under half the start's, a
  // residual of kGrowthWeight per start's slope lost (0 elsewhere). Without it, the lab
  // frames' refit from the carpet calibration moved 10 px stopped growing right at its
  // smallest radius and could not be used.
  static constexpr double kGrowthWeight = 100.0;
  double growthResidual(const State& s, const PriorPoint& q) const {
    const double slope = radialAt(s.coeffs, scale_, q.rho).slope;
    return std::max(0.0, kGrowthWeight * (0.5 - slope / q.slope));
  }

  static void accumulate(const std::vector<std::pair<int, double>>& row, double w, double r,
                         Eigen::MatrixXd* h, Eigen::VectorXd* g) {
    for (const auto& [i, ji] : row) {
      (*g)[i] += w * ji * r;
      for (const auto& [j, jj] : row) (*h)(i, j) += w * ji * jj;
    }
  }

  const RadialCalibration& start_;
  const NearestLineGrid& field_;
  RefineOptions o_;
  double scale_;
  double half_width_m_;
  Eigen::VectorXd start_coeffs_;
  std::vector<Eigen::Vector2d> marks_;
  std::vector<std::vector<Eigen::Vector2d>> pixels_;
  std::vector<PriorPoint> prior_;
  double height_m_ = 0;  // the tilt's viewpoint height; 0: no tilt
  Eigen::Vector2d start_tilt_{0, 0};
  int tilt_offset_ = 0;
  int spread_offset_ = 0, center_offset_ = 0, coeff_offset_ = 0, pose_offset_ = 0, params_ = 0;
};

// Residual figures of `observations` (valid ones only).
RefineResiduals summarize(const std::vector<Observation>& observations, double gate) {
  RefineResiduals r;
  std::vector<double> metres, pixels;
  int within = 0;
  for (const Observation& ob : observations) {
    if (!ob.valid) continue;
    metres.push_back(ob.abs_m);
    pixels.push_back(std::abs(ob.residual_px));
    if (std::abs(ob.residual_px) < gate) ++within;
  }
  r.points = static_cast<int>(metres.size());
  if (r.points == 0) return r;
  r.median_m = quantile(metres, 0.5);
  r.p90_m = quantile(metres, 0.9);
  r.median_px = quantile(pixels, 0.5);
  r.within_gate = static_cast<double>(within) / r.points;
  return r;
}

std::vector<std::vector<Observation>> observeAll(const Problem& problem, const State& s) {
  std::vector<std::vector<Observation>> out(problem.frames());
  for (std::size_t f = 0; f < problem.frames(); ++f) {
    for (const Eigen::Vector2d& p : problem.pixels(f)) out[f].push_back(problem.observe(s, f, p));
  }
  return out;
}

// One round: the frames' pixels fitted from `start` and their poses.
struct Round {
  std::vector<std::size_t> frames;  // indices of the frames fitted
  std::vector<std::string> names;
  std::vector<Pose2> start_poses;
  State state;
  RadialCalibration calibration;
  std::vector<std::vector<Observation>> before, after;
  std::vector<RefineResult::Gate> gates;
};

// The state's calibration over the start's radii, held to where D(rho) stops growing if
// it does (near the horizon, where the floor runs away per pixel, a refit can turn it).
RadialCalibration calibrationOf(const State& s, const RadialCalibration& start, double height_m) {
  RadialCalibration c(s.center, start.maxRadiusPx(),
                      std::vector<double>(s.coeffs.data(), s.coeffs.data() + s.coeffs.size()));
  c.setMinRadiusPx(start.minRadiusPx());
  c.setMaskPath(start.maskPath());
  if (height_m > 0) c.setTilt(ViewTilt{height_m, s.tilt.x(), s.tilt.y()});
  if (const std::optional<double> fall = c.firstFallPx()) {
    if (*fall <= c.minRadiusPx() + 1.0) {
      throw InputError(
          "refine: the refined floor distance does not grow with the radius "
          "from " +
          std::to_string(c.minRadiusPx()) + " px out");
    }
    c = c.truncated(*fall);
  }
  return c;
}

Round fitRound(const RadialCalibration& start, double spread_px, const NearestLineGrid& field,
               const std::vector<std::size_t>& indices, const std::vector<RefineFrame>& frames,
               const RefineOptions& options) {
  const Problem problem(start, field, frames, options);
  std::vector<Pose2> poses;
  for (const RefineFrame& f : frames) poses.push_back(f.start);
  State s = State::at(start, spread_px, poses);
  Round round{indices, {}, s.poses, s, start, observeAll(problem, s), {}, {}};
  for (const RefineFrame& f : frames) round.names.push_back(f.name);

  Eigen::MatrixXd h, a;
  Eigen::VectorXd g;
  for (std::size_t k = 0; k < options.gates_px.size(); ++k) {
    const double gate = options.gates_px[k];
    const bool edges = static_cast<int>(k) >= options.centerline_gates;
    RefineResult::Gate report;
    report.gate_px = gate;
    report.edges = edges;
    double mu = 1e-4;
    double current = problem.cost(s, gate, edges);
    for (int step = 0; step < options.max_steps; ++step) {
      problem.linearize(s, gate, edges, &h, &g);
      const double floor_damping = 1e-9 * std::max(h.diagonal().maxCoeff(), 1.0);
      bool accepted = false;
      Eigen::VectorXd delta;
      for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
        a = h;
        a.diagonal() += mu * h.diagonal() + Eigen::VectorXd::Constant(h.rows(), floor_damping);
        delta = a.ldlt().solve(-g);
        if (!delta.allFinite()) {
          mu *= 4;
          continue;
        }
        const State next = problem.apply(s, delta);
        const double c = problem.cost(next, gate, edges);
        if (c < current) {
          s = next;
          current = c;
          mu = std::max(mu / 3, 1e-12);
          accepted = true;
        } else {
          mu *= 4;
        }
      }
      report.steps = step + 1;
      if (!accepted) {  // no step lowers the loss: at its minimum to the damping's resolution
        report.converged = true;
        report.last_step_px = 0;
        break;
      }
      report.last_step_px = problem.calibrationMovePx(delta);
      const auto [move_m, turn_rad] = problem.poseMove(delta);
      if (report.last_step_px < options.tolerance_px && move_m < 1e-4 && turn_rad < 1e-5) {
        report.converged = true;
        break;
      }
    }
    report.cost = current;
    round.gates.push_back(report);
  }
  round.state = s;
  round.calibration = calibrationOf(s, start, problem.heightM());
  round.after = observeAll(problem, s);
  return round;
}

// How many of a frame's pixels land on the field at its starting pose.
std::size_t mappedPixels(const RadialCalibration& c, const NearestLineGrid& field,
                         const RefineFrame& frame, const RefineOptions& options) {
  const Problem problem(c, field, {frame}, options);
  const std::vector<Observation> obs = observeAll(problem, State::at(c, 1.0, {frame.start}))[0];
  return static_cast<std::size_t>(
      std::count_if(obs.begin(), obs.end(), [](const Observation& ob) { return ob.valid; }));
}

}  // namespace

RefineResult refineCalibration(const RadialCalibration& start, const NearestLineGrid& field,
                               const std::vector<std::string>& names, const RefineObserver& observe,
                               const RefineOptions& options) {
  options.check();
  if (names.empty()) throw InputError("refine: no frames");
  if (options.fit_tilt && !start.tilt() && !(options.viewpoint_height_m > 0)) {
    throw InputError(
        "refine: fitting the tilt needs the viewpoint's height above the floor "
        "(viewpoint_height_m), the starting calibration has no tilt to take it from");
  }
  std::vector<Round> rounds;
  RadialCalibration current = start;
  double spread_px = 1.0;
  std::vector<std::string> left_out;
  for (int r = 0; r < options.rounds; ++r) {
    std::vector<std::size_t> indices;
    std::vector<RefineFrame> frames;
    left_out.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::optional<RefineFrame> f = observe(i, current);
      // Too few pixels on the field at its pose: no frame to fit.
      if (!f || mappedPixels(current, field, *f, options) < kMinPixelsPerFrame) {
        left_out.push_back(names[i]);
        continue;
      }
      f->name = names[i];
      indices.push_back(i);
      frames.push_back(std::move(*f));
    }
    if (frames.empty()) {
      throw InputError("refine: no frame gives a pose at the " +
                       std::string(r == 0 ? "starting" : "refined") + " calibration");
    }
    rounds.push_back(fitRound(current, spread_px, field, indices, frames, options));
    current = rounds.back().calibration;
    spread_px = rounds.back().state.spread_px;
  }
  const Round& first = rounds.front();
  const Round& last = rounds.back();
  RefineResult result(last.calibration);
  result.center_shift_px = last.state.center - start.center();
  result.edge_spread_px = last.state.spread_px;
  result.left_out = left_out;
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    for (RefineResult::Gate g : rounds[r].gates) {
      g.round = static_cast<int>(r) + 1;
      result.gates.push_back(g);
    }
  }
  result.converged = last.gates.back().converged;

  const double last_gate = options.gates_px.back();
  std::vector<Observation> all_before, all_after;
  for (const auto& frame : first.before)
    all_before.insert(all_before.end(), frame.begin(), frame.end());
  for (std::size_t k = 0; k < last.frames.size(); ++k) {
    // The frame as it started: in the first round, or the first round that had it.
    const Round* from = nullptr;
    std::size_t at = 0;
    for (const Round& round : rounds) {
      const auto it = std::find(round.frames.begin(), round.frames.end(), last.frames[k]);
      if (it != round.frames.end()) {
        from = &round;
        at = static_cast<std::size_t>(it - round.frames.begin());
        break;
      }
    }
    result.frames.push_back({last.names[k], from->start_poses[at], last.state.poses[k],
                             summarize(from->before[at], last_gate),
                             summarize(last.after[k], last_gate)});
    all_after.insert(all_after.end(), last.after[k].begin(), last.after[k].end());
  }
  result.before = summarize(all_before, last_gate);
  result.after = summarize(all_after, last_gate);
  const double edges[] = {0, 1, 2, 3, 4, 5, 6, 8, 10, 14, std::numeric_limits<double>::infinity()};
  for (std::size_t b = 0; b + 1 < std::size(edges); ++b) {
    const auto in_band = [&](const std::vector<Observation>& all) {
      std::vector<Observation> out;
      for (const Observation& ob : all) {
        if (ob.valid && ob.distance_m >= edges[b] && ob.distance_m < edges[b + 1])
          out.push_back(ob);
      }
      return summarize(out, last_gate);
    };
    RefineDistanceBand band{edges[b], edges[b + 1], in_band(all_before), in_band(all_after)};
    if (band.before.points > 0 || band.after.points > 0) result.by_distance.push_back(band);
  }
  return result;
}

RefineResult refineCalibration(const RadialCalibration& start, const NearestLineGrid& field,
                               const std::vector<RefineFrame>& frames,
                               const RefineOptions& options) {
  RefineOptions once = options;
  once.rounds = 1;
  std::vector<std::string> names;
  for (const RefineFrame& f : frames) names.push_back(f.name);
  return refineCalibration(
      start, field, names,
      [&frames](std::size_t i, const RadialCalibration&) { return std::optional(frames[i]); },
      once);
}

}  // namespace omnipitch
