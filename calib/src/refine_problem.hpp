#pragma once
// Private to calib refine (refine.cpp): the refit's state and its residual model, the
// residuals of every edge pixel with their Jacobians (Problem), apart from the rounds
// that solve it and the report. The model is refine.hpp's.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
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

}  // namespace omnipitch::refine_detail
