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
#include "refine_problem.hpp"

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

using refine_detail::Observation;
using refine_detail::Problem;
using refine_detail::State;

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
