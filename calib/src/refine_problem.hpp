#pragma once
// Private to calib refine (refine.cpp): the refit's unknowns as Ceres' parameter blocks
// (State), an edge pixel's residual with its Jacobian (Problem::observe, EdgeResidual), the
// prior that holds D(rho) where no line is seen (PriorResidual), the truncated Cauchy loss,
// and one gate's problem put together for Ceres (Problem::addGate). The model is
// refine.hpp's; the rounds and the report are refine.cpp's.
//
// The Jacobians are written out rather than left to automatic differentiation: a pixel's
// residual goes through the field's nearest-line query, which is not code a Jet can run
// through, and everything after it is the tilt map and the polynomial, whose derivatives
// radial_model.hpp already has and tests/mirror/ checks against finite differences;
// tests/calib/refine_jacobian_test.cpp checks this file's against Ceres' numeric ones. They
// hold the residual's pixel scale sigma constant, a Gauss-Newton weight: exact on straight
// lines but for the center's and the heading's columns (9.5 % off at worst), see there.

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <utility>
#include <variant>
#include <vector>

#include "omnipitch/calib/refine.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/mirror/radial_model.hpp"

namespace omnipitch::refine_detail {

// D(rho) and dD/drho for coefficients in rho / scale.
struct Radial {
  double value = 0, slope = 0;
};

template <typename Coefficients>
Radial radialAt(const Coefficients& c, double scale, double rho) {
  const RadialValue<double> r = radialPolynomial(c, rho / scale);
  return {r.value, r.slope / scale};
}

// The refit's unknowns, each member one of Ceres' parameter blocks: its doubles are
// contiguous and stay where they are while a solve points at them.
struct State {
  double spread_px = 1.0;  // s of the edge model, pixels (refine.hpp)
  Eigen::Vector2d center;
  Eigen::VectorXd coeffs;
  Eigen::Vector2d tilt{0, 0};          // about x, about y (radians)
  std::vector<Eigen::Vector3d> poses;  // per frame: x, y (metres), theta (radians)

  Pose2 pose(std::size_t f) const { return {poses[f].x(), poses[f].y(), poses[f].z()}; }

  static State at(const RadialCalibration& c, double spread_px, const std::vector<Pose2>& poses) {
    State s;
    s.spread_px = spread_px;
    s.center = c.center();
    s.coeffs = Eigen::Map<const Eigen::VectorXd>(
        c.coefficients().data(), static_cast<Eigen::Index>(c.coefficients().size()));
    if (c.tilt()) s.tilt = {c.tilt()->about_x_rad, c.tilt()->about_y_rad};
    for (const Pose2& p : poses) s.poses.emplace_back(p.x(), p.y(), p.theta);
    return s;
  }
};

// What one pixel's residual reads: a view into a State, or into the blocks Ceres hands
// a cost function.
struct Unknowns {
  double spread_px;
  Eigen::Map<const Eigen::Vector2d> center;
  Eigen::Map<const Eigen::VectorXd> coeffs;
  Eigen::Map<const Eigen::Vector2d> tilt;
  Pose2 pose;

  static Unknowns of(const State& s, std::size_t f) {
    return {s.spread_px, Eigen::Map<const Eigen::Vector2d>(s.center.data()),
            Eigen::Map<const Eigen::VectorXd>(s.coeffs.data(), s.coeffs.size()),
            Eigen::Map<const Eigen::Vector2d>(s.tilt.data()), s.pose(f)};
  }
};

// One edge pixel at a state: its residual and what its Jacobian needs.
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

// The Cauchy loss b log(1 + s / b), b = scale^2, of the squared residual s, flat beyond
// the gate: what lies further than the gate (a robot's edge, the carpet's border) adds a
// constant and does not pull. Ceres' cost is half of it.
class TruncatedCauchy final : public ceres::LossFunction {
 public:
  TruncatedCauchy(double scale_px, double gate_px)
      : b_(scale_px * scale_px), g2_(gate_px * gate_px) {}
  void Evaluate(double s, double rho[3]) const override {
    if (s >= g2_) {
      rho[0] = b_ * std::log1p(g2_ / b_);
      rho[1] = rho[2] = 0.0;
      return;
    }
    const double inv = 1.0 / (1.0 + s / b_);
    rho[0] = b_ * std::log1p(s / b_);
    rho[1] = inv;
    rho[2] = -inv * inv / b_;
  }

 private:
  double b_, g2_;
};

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
    height_m_ = start.tilt() ? start.tilt()->viewpoint_height_m
                : o.fit_tilt ? o.viewpoint_height_m
                             : 0.0;
    if (start.tilt()) start_tilt_ = {start.tilt()->about_x_rad, start.tilt()->about_y_rad};
    start_coeffs_ = Eigen::Map<const Eigen::VectorXd>(
        start.coefficients().data(), static_cast<Eigen::Index>(start.coefficients().size()));
    for (double rho = start.minRadiusPx(); rho <= start.maxRadiusPx(); rho += o.prior_step_px) {
      const Radial r = radialAt(start_coeffs_, scale_, rho);
      prior_.push_back({rho, r.value, std::max(r.slope, 1e-6)});
    }
  }

  double heightM() const { return height_m_; }
  std::size_t frames() const { return pixels_.size(); }
  const std::vector<Eigen::Vector2d>& pixels(std::size_t f) const { return pixels_[f]; }

  // `edges` false: the residual is the distance to the centerline (e = 0), see fitRound.
  Observation observe(const Unknowns& x, const Eigen::Vector2d& p, bool edges = true) const {
    Observation ob;
    const Eigen::Vector2d offset = p - x.center;
    const double rho = offset.norm();
    if (rho < start_.minRadiusPx() || rho > start_.maxRadiusPx() || rho < 1e-9) return ob;
    const Radial rad = radialAt(x.coeffs, scale_, rho);
    if (!(rad.value > 0)) return ob;
    ob.u = offset / rho;
    ob.x = rho / scale_;
    const TiltMap tilted = tiltMap(rad.value * ob.u, height_m_, x.tilt.x(), x.tilt.y());
    if (!tilted.ok) return ob;
    ob.q_robot = tilted.q;
    ob.dq_dv = tilted.dq_dv;
    ob.dq_dangles = tilted.dq_dangles;
    const Eigen::Vector2d q = x.pose * ob.q_robot;
    if (!field_.covers(q)) return ob;
    const Eigen::Vector2d nearest = field_.nearestCenterlinePoint(q);
    for (const Eigen::Vector2d& m : marks_) {
      if ((nearest - m).squaredNorm() < 1e-18) return ob;  // a mark's center: no line there
    }
    const double d = (q - nearest).norm();
    if (d < 1e-9) return ob;
    ob.n_field = (q - nearest) / d;
    ob.n_robot = x.pose.rotation().transpose() * ob.n_field;
    const Eigen::Matrix2d uu = ob.u * ob.u.transpose();
    ob.floor_per_px =
        ob.dq_dv * (rad.slope * uu + (rad.value / rho) * (Eigen::Matrix2d::Identity() - uu));
    // The pixel scale from the start's polynomial and tilt, not the state's: a scale that
    // moved with the fit would let it shrink residuals by stretching D(rho) where the floor
    // is coarse.
    const Radial ref = radialAt(start_coeffs_, scale_, rho);
    const TiltMap ref_tilt = tiltMap(ref.value * ob.u, height_m_, start_tilt_.x(), start_tilt_.y());
    if (!ref_tilt.ok) return ob;
    const Eigen::Matrix2d ref_per_px =
        ref_tilt.dq_dv * (ref.slope * uu + (ref.value / rho) * (Eigen::Matrix2d::Identity() - uu));
    ob.sigma = (ref_per_px.transpose() * ob.n_robot).norm();
    if (!(ob.sigma > 0)) return ob;
    // The paint edge's offset from the centerline where Canny sees both edges.
    ob.half_px = half_width_m_ / ob.sigma;
    const double e_px = std::hypot(ob.half_px, x.spread_px);
    const double e = edges ? e_px * ob.sigma : 0.0;
    ob.residual_px = (d - e) / ob.sigma;
    ob.abs_m = std::abs(d - e);
    ob.distance_m = ob.q_robot.norm();
    ob.valid = true;
    return ob;
  }

  // One gate's problem on `s`'s blocks: a residual per edge pixel under `loss` (not
  // owned), the prior on D(rho), and the unknowns the options do not fit held constant.
  // The nearest line is picked again at every evaluation.
  void addGate(State* s, const ceres::LossFunction* loss, bool edges, ceres::Problem* cp) const {
    const int n = static_cast<int>(s->coeffs.size());
    for (std::size_t f = 0; f < pixels_.size(); ++f) {
      for (const Eigen::Vector2d& p : pixels_[f]) {
        cp->AddResidualBlock(
            new EdgeResidual(*this, p, n, edges), const_cast<ceres::LossFunction*>(loss),
            &s->spread_px, s->center.data(), s->coeffs.data(), s->tilt.data(), s->poses[f].data());
      }
    }
    for (const PriorPoint& q : prior_)
      cp->AddResidualBlock(new PriorResidual(*this, q, n), nullptr, s->coeffs.data());
    if (!edges) cp->SetParameterBlockConstant(&s->spread_px);
    if (!o_.fit_center) cp->SetParameterBlockConstant(s->center.data());
    if (!o_.fit_radial) cp->SetParameterBlockConstant(s->coeffs.data());
    if (!o_.fit_tilt) cp->SetParameterBlockConstant(s->tilt.data());
  }

  // How far the calibration moved from `a` to `b`, in pixels: the center, and D(rho) at
  // the prior's radii over the start's slope there.
  double calibrationMovePx(const State& a, const State& b) const {
    double move = (b.center - a.center).norm();
    const Eigen::VectorXd dc = b.coeffs - a.coeffs;
    for (const PriorPoint& q : prior_)
      move = std::max(move, std::abs(radialAt(dc, scale_, q.rho).value) / q.slope);
    return move;
  }

  // The largest pose change from `a` to `b`: translation (metres) and rotation (radians,
  // the tilt's angles too).
  static std::pair<double, double> poseMove(const State& a, const State& b) {
    double t = 0, r = (b.tilt - a.tilt).cwiseAbs().maxCoeff();
    for (std::size_t f = 0; f < a.poses.size(); ++f) {
      const Eigen::Vector3d d = b.poses[f] - a.poses[f];
      t = std::max(t, d.head<2>().norm());
      r = std::max(r, std::abs(d.z()));
    }
    return {t, r};
  }

  struct PriorPoint {
    double rho, value, slope;  // the start's D and dD/drho at rho
  };

  // An edge pixel's residual. Blocks: the spread (1), the center (2), the coefficients
  // (n), the tilt (2) and the frame's pose (3). A pixel the state maps off the field or
  // out of the calibration's radii has none (0, no slope).
  class EdgeResidual final : public ceres::CostFunction {
   public:
    EdgeResidual(const Problem& problem, const Eigen::Vector2d& pixel, int coeffs, bool edges)
        : problem_(problem), pixel_(pixel), edges_(edges) {
      set_num_residuals(1);
      *mutable_parameter_block_sizes() = {1, 2, coeffs, 2, 3};
    }

    bool Evaluate(double const* const* p, double* residual, double** jacobians) const override {
      const int n = parameter_block_sizes()[2];
      const Unknowns x{p[0][0], Eigen::Map<const Eigen::Vector2d>(p[1]),
                       Eigen::Map<const Eigen::VectorXd>(p[2], n),
                       Eigen::Map<const Eigen::Vector2d>(p[3]), Pose2(p[4][0], p[4][1], p[4][2])};
      const Observation ob = problem_.observe(x, pixel_, edges_);
      residual[0] = ob.valid ? ob.residual_px : 0.0;
      if (jacobians == nullptr) return true;
      for (int b = 0; b < 5; ++b) {
        if (jacobians[b]) std::fill_n(jacobians[b], parameter_block_sizes()[b], 0.0);
      }
      if (!ob.valid) return true;
      if (jacobians[0] && edges_)
        jacobians[0][0] = -x.spread_px / std::hypot(ob.half_px, x.spread_px);
      if (jacobians[1]) {
        // d q / d c = -R floor_per_px, so d r / d c = -(floor_per_px^T n_robot) / sigma.
        const Eigen::Vector2d dc = -(ob.floor_per_px.transpose() * ob.n_robot) / ob.sigma;
        jacobians[1][0] = dc.x();
        jacobians[1][1] = dc.y();
      }
      if (jacobians[2]) {
        const double along = ob.n_robot.dot(ob.dq_dv * ob.u) / ob.sigma;
        double power = 1.0;
        for (int k = 0; k < n; ++k, power *= ob.x) jacobians[2][k] = along * power;
      }
      if (jacobians[3]) {
        const Eigen::Vector2d dt = ob.dq_dangles.transpose() * ob.n_robot / ob.sigma;
        jacobians[3][0] = dt.x();
        jacobians[3][1] = dt.y();
      }
      if (jacobians[4]) {
        const Eigen::Matrix2d rot = x.pose.rotation();
        Eigen::Matrix2d rot_dtheta;
        rot_dtheta << -rot(1, 0), -rot(0, 0), rot(0, 0), -rot(1, 0);
        jacobians[4][0] = ob.n_field.x() / ob.sigma;
        jacobians[4][1] = ob.n_field.y() / ob.sigma;
        jacobians[4][2] = ob.n_field.dot(rot_dtheta * ob.q_robot) / ob.sigma;
      }
      return true;
    }

   private:
    const Problem& problem_;
    Eigen::Vector2d pixel_;
    bool edges_;
  };

  // The prior at one radius: D there held to the start's (one pixel's worth of evidence),
  // and a barrier that keeps D growing: where its slope falls under half the start's, a
  // residual of kGrowthWeight per start's slope lost (0 elsewhere). Without the barrier,
  // the lab frames' refit from the carpet calibration moved 10 px stopped growing right at
  // its smallest radius and could not be used.
  class PriorResidual final : public ceres::CostFunction {
   public:
    static constexpr double kGrowthWeight = 100.0;

    PriorResidual(const Problem& problem, const PriorPoint& q, int coeffs)
        : scale_(problem.scale_), q_(q) {
      set_num_residuals(2);
      *mutable_parameter_block_sizes() = {coeffs};
    }

    bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
      const int n = parameter_block_sizes()[0];
      const Radial r = radialAt(Eigen::Map<const Eigen::VectorXd>(p[0], n), scale_, q_.rho);
      residuals[0] = (r.value - q_.value) / q_.slope;
      residuals[1] = std::max(0.0, kGrowthWeight * (0.5 - r.slope / q_.slope));
      if (jacobians == nullptr || jacobians[0] == nullptr) return true;
      Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> j(jacobians[0], 2, n);
      j.setZero();
      const double x = q_.rho / scale_;
      double power = 1.0, below = 0.0;  // x^k, x^(k-1)
      for (int k = 0; k < n; ++k, below = power, power *= x) {
        j(0, k) = power / q_.slope;
        // d slope / d c_k = k x^(k-1) / scale
        if (residuals[1] > 0) j(1, k) = -kGrowthWeight * k * below / (scale_ * q_.slope);
      }
      return true;
    }

   private:
    double scale_;
    PriorPoint q_;
  };

 private:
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
};

}  // namespace omnipitch::refine_detail
