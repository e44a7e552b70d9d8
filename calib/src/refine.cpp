#include "omnipitch/calib/refine.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/common/text.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/mirror/radial_model.hpp"
#include "refine_problem.hpp"
#include "solver_options.hpp"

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
using refine_detail::TruncatedCauchy;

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
    const refine_detail::Unknowns x = refine_detail::Unknowns::of(s, f);
    for (const Eigen::Vector2d& p : problem.pixels(f)) out[f].push_back(problem.observe(x, p));
  }
  return out;
}

std::vector<Observation> flatten(const std::vector<std::vector<Observation>>& frames) {
  std::vector<Observation> all;
  for (const auto& frame : frames) all.insert(all.end(), frame.begin(), frame.end());
  return all;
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
  c.setImageSize(start.imageSize());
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

// Stops a gate's solve once a step moves no pixel more than tolerance_px and no pose more
// than kPoseToleranceM and kTurnToleranceRad (Ceres' own tolerances are relative to the
// cost and the parameters, not physical); keeps the last step's size for the report.
class StepWatch final : public ceres::IterationCallback {
 public:
  static constexpr double kPoseToleranceM = 1e-4;
  static constexpr double kTurnToleranceRad = 1e-5;

  StepWatch(const Problem& problem, const State& state, double tolerance_px)
      : problem_(problem), state_(state), last_(state), tolerance_px_(tolerance_px) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration == 0 || !it.step_is_successful) return ceres::SOLVER_CONTINUE;
    last_step_px_ = problem_.calibrationMovePx(last_, state_);
    const auto [move_m, turn_rad] = Problem::poseMove(last_, state_);
    last_ = state_;
    const bool still =
        last_step_px_ < tolerance_px_ && move_m < kPoseToleranceM && turn_rad < kTurnToleranceRad;
    return still ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }
  double lastStepPx() const { return last_step_px_; }

 private:
  const Problem& problem_;
  const State& state_;  // the blocks Ceres updates every iteration
  State last_;
  double tolerance_px_;
  double last_step_px_ = 0;
};

ceres::Solver::Options solverOptions(int max_steps) {
  ceres::Solver::Options o = denseSolverOptions();
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Tens of unknowns, thousands of residuals: the normal equations are small and dense.
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.max_num_iterations = max_steps;
  // Each evaluation picks every pixel's nearest line again, so the loss is only piecewise
  // smooth and a step that crosses a switch may raise it a little before the next lowers
  // it: on the lab's frames (both calibrations) non-monotonic steps took 30 % fewer steps
  // than monotonic ones, left 2 gates of 16 unconverged instead of 5, and ended lower.
  o.use_nonmonotonic_steps = true;
  // StepWatch decides in pixels and metres; these only stop a solve that cannot move.
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-12;
  o.update_state_every_iteration = true;  // StepWatch reads the blocks
  return o;
}

Round fitRound(const RadialCalibration& start, double spread_px, const NearestLineGrid& field,
               const std::vector<std::size_t>& indices, const std::vector<RefineFrame>& frames,
               const RefineOptions& options) {
  const Problem problem(start, field, frames, options);
  std::vector<Pose2> poses;
  for (const RefineFrame& f : frames) poses.push_back(f.start);
  State s = State::at(start, spread_px, poses);
  Round round{indices, {}, poses, s, start, observeAll(problem, s), {}, {}};
  for (const RefineFrame& f : frames) round.names.push_back(f.name);

  for (std::size_t k = 0; k < options.gates_px.size(); ++k) {
    const double gate = options.gates_px[k];
    const bool edges = static_cast<int>(k) >= options.centerline_gates;
    const TruncatedCauchy loss(options.loss_scale_px, gate);
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem cp(po);
    problem.addGate(&s, &loss, edges, &cp);
    StepWatch watch(problem, s, options.tolerance_px);
    ceres::Solver::Options so = solverOptions(options.max_steps);
    so.callbacks.push_back(&watch);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &cp, &summary);

    RefineResult::Gate report;
    report.gate_px = gate;
    report.edges = edges;
    report.steps = static_cast<int>(summary.iterations.size()) - 1;  // the first is the start
    report.converged = summary.termination_type == ceres::USER_SUCCESS ||
                       summary.termination_type == ceres::CONVERGENCE;
    report.last_step_px = watch.lastStepPx();
    report.cost = summary.final_cost;
    round.gates.push_back(report);
    if (k + 1 == options.gates_px.size()) {
      round.after = observeAll(problem, s);
    }
  }
  round.state = s;
  round.calibration = calibrationOf(s, start, problem.heightM());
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

// One round's frames, observed at `current`: those with a pose and 20 pixels or more on
// the field at it, accepted by the localizer where `accepted_only` (their indices in
// `names`), and "name: why" for the others.
struct Observed {
  std::vector<std::size_t> indices;
  std::vector<RefineFrame> frames;
  std::vector<std::string> left_out;
};

Observed observeFrames(const std::vector<std::string>& names, const RefineObserver& observe,
                       const RadialCalibration& current, const NearestLineGrid& field,
                       const RefineOptions& options, bool accepted_only) {
  Observed out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::optional<RefineFrame> f = observe(i, current);
    // Too few pixels on the field at its pose: no frame to fit.
    if (!f) {
      out.left_out.push_back(names[i] + ": no pose");
      continue;
    }
    if (mappedPixels(current, field, *f, options) < kMinPixelsPerFrame) {
      out.left_out.push_back(names[i] + ": under " + std::to_string(kMinPixelsPerFrame) +
                             " pixels on the field");
      continue;
    }
    if (accepted_only && !f->accepted) {
      out.left_out.push_back(names[i] + ": its pose refused (" + f->refusal + ")");
      continue;
    }
    f->name = names[i];
    out.indices.push_back(i);
    out.frames.push_back(std::move(*f));
  }
  return out;
}

// The residuals before and after by floor distance, the bands with points on either side.
std::vector<RefineDistanceBand> distanceBands(const std::vector<Observation>& before,
                                              const std::vector<Observation>& after, double gate) {
  const double edges[] = {0, 1, 2, 3, 4, 5, 6, 8, 10, 14, std::numeric_limits<double>::infinity()};
  std::vector<RefineDistanceBand> bands;
  for (std::size_t b = 0; b + 1 < std::size(edges); ++b) {
    const auto in_band = [&](const std::vector<Observation>& all) {
      std::vector<Observation> out;
      for (const Observation& ob : all) {
        if (ob.valid && ob.distance_m >= edges[b] && ob.distance_m < edges[b + 1])
          out.push_back(ob);
      }
      return summarize(out, gate);
    };
    RefineDistanceBand band{edges[b], edges[b + 1], in_band(before), in_band(after)};
    if (band.before.points > 0 || band.after.points > 0) bands.push_back(band);
  }
  return bands;
}

// The refits without each distinct pose's frames: the last gate alone, from the result
// and its poses.
RefineUncertainty jackknife(const RefineResult& result, const NearestLineGrid& field,
                            std::vector<RefineFrame> frames, const std::vector<int>& groups,
                            const RefineOptions& options) {
  RefineOptions once = options;
  once.gates_px = {options.gates_px.back()};
  once.centerline_gates = 0;
  once.jackknife = false;
  for (std::size_t k = 0; k < frames.size(); ++k) frames[k].start = result.frames[k].refined;
  const RadialCalibration& c = result.calibration;
  RefineUncertainty u;
  std::vector<double> radii;
  for (const double d : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}) {
    if (const std::optional<double> rho = c.radiusAt(d)) {
      radii.push_back(*rho);
      u.distances.push_back({d, 0.0});
    }
  }
  u.poses = static_cast<std::size_t>(*std::max_element(groups.begin(), groups.end()) + 1);
  std::vector<Eigen::Vector2d> centers;
  std::vector<std::vector<double>> distances(radii.size());
  for (int g = 0; g < static_cast<int>(u.poses); ++g) {
    std::vector<RefineFrame> kept;
    for (std::size_t k = 0; k < frames.size(); ++k)
      if (groups[k] != g) kept.push_back(frames[k]);
    const RefineResult r = refineCalibration(c, field, kept, once);
    centers.push_back(r.calibration.center());
    for (std::size_t i = 0; i < radii.size(); ++i)
      distances[i].push_back(r.calibration.distance(radii[i]).value_or(NAN));
  }
  // Over the refits that hold the value (a refit held to a shorter reach has no floor
  // distance beyond it); NaN with fewer than two.
  const auto sd = [](const std::vector<double>& all) {
    std::vector<double> x;
    for (const double v : all)
      if (std::isfinite(v)) x.push_back(v);
    const double n = static_cast<double>(x.size());
    if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    double mean = 0, squares = 0;
    for (const double v : x) mean += v / n;
    for (const double v : x) squares += (v - mean) * (v - mean);
    return std::sqrt((n - 1) / n * squares);
  };
  std::vector<double> xs, ys;
  for (const Eigen::Vector2d& c2 : centers) {
    xs.push_back(c2.x());
    ys.push_back(c2.y());
  }
  u.center_sd_px = {sd(xs), sd(ys)};
  std::vector<RefineUncertainty::Distance> held;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double s = sd(distances[i]);
    if (std::isfinite(s)) held.push_back({u.distances[i].distance_m, s});
  }
  u.distances = std::move(held);
  return u;
}

// What the edge pixels within the last gate (`after`) fix: how many lie 2 m or more from
// the robot, and the share whose line runs along the field's less seen axis.
void countEvidence(const std::vector<Observation>& after, double gate, RefineResult* result) {
  std::size_t along_x = 0, along_y = 0, far = 0;
  for (const Observation& ob : after) {
    if (!ob.valid || std::abs(ob.residual_px) > gate) continue;
    far += ob.distance_m >= kFarM;
    // The normal of a line along x points along y, and the other way; an arc's counts
    // for the axis it is nearer.
    (std::abs(ob.n_field.y()) >= std::abs(ob.n_field.x()) ? along_x : along_y) += 1;
  }
  result->far_pixels = far;
  const std::size_t all = along_x + along_y;
  result->minor_direction_share =
      all == 0 ? 0.0 : static_cast<double>(std::min(along_x, along_y)) / static_cast<double>(all);
}

// The result's distinct poses, its verdict and, if asked, its jackknife.
void judgeDegeneracy(const NearestLineGrid& field, const std::vector<RefineFrame>& frames,
                     const RefineOptions& options, RefineResult* result) {
  std::vector<Pose2> poses;
  for (const RefinedFrame& f : result->frames) poses.push_back(f.refined);
  const std::vector<int> groups = poseGroups(poses);
  result->distinct_poses = distinctPoses(poses);
  if ((options.fit_center || options.fit_radial) && result->distinct_poses < kMinDistinctPoses) {
    result->degenerate = printed(
        "the center and the radial law: %zu frame(s) at %zu distinct pose(s) (%.2f m or %.0f "
        "deg apart); a center shift and a pose shift look alike from one pose, and %zu or more "
        "poses fix them apart",
        poses.size(), result->distinct_poses, kDistinctPoseM, kDistinctPoseDeg, kMinDistinctPoses);
    return;
  }
  if ((options.fit_center || options.fit_radial) &&
      result->minor_direction_share < kMinMinorDirectionShare) {
    result->degenerate = printed(
        "the center: %.1f %% of the line edges run along the field's other axis (%.0f %% or "
        "more fix it): lines of one direction leave the center and the poses free along them",
        100 * result->minor_direction_share, 100 * kMinMinorDirectionShare);
    return;
  }
  if (options.fit_radial && result->far_pixels < kMinFarPixels) {
    result->degenerate = printed(
        "the radial law beyond %.0f m: %zu line edge pixels there (%zu or more fix it); "
        "the polynomial there is the start's",
        kFarM, result->far_pixels, kMinFarPixels);
    return;
  }
  if (!options.jackknife) return;
  result->uncertainty = jackknife(*result, field, frames, groups, options);
  // The calibration carries it: the localizer's checks expect what it cannot promise.
  std::vector<FloorSd> floor_sd;
  for (const RefineUncertainty::Distance& d : result->uncertainty->distances)
    floor_sd.push_back({d.distance_m, d.sd_m});
  result->calibration.setFloorSd(std::move(floor_sd));
}

}  // namespace

std::vector<int> poseGroups(const std::vector<Pose2>& poses, double apart_m, double apart_deg) {
  std::vector<int> groups;
  std::vector<Pose2> firsts;
  for (const Pose2& q : poses) {
    int group = -1;
    for (std::size_t g = 0; g < firsts.size() && group < 0; ++g) {
      const double turn = std::abs(std::remainder(firsts[g].theta - q.theta, 2 * M_PI));
      if ((firsts[g].t - q.t).norm() < apart_m && turn * kDegPerRad < apart_deg)
        group = static_cast<int>(g);
    }
    if (group < 0) {
      group = static_cast<int>(firsts.size());
      firsts.push_back(q);
    }
    groups.push_back(group);
  }
  return groups;
}

std::size_t distinctPoses(const std::vector<Pose2>& poses) {
  const std::vector<int> groups = poseGroups(poses);
  return groups.empty()
             ? 0
             : static_cast<std::size_t>(*std::max_element(groups.begin(), groups.end()) + 1);
}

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
  std::vector<RefineFrame> last_frames;
  for (int r = 0; r < options.rounds; ++r) {
    const bool last_round = r + 1 == options.rounds;
    Observed seen = observeFrames(names, observe, current, field, options,
                                  last_round && !options.refused_in_last_round);
    if (seen.frames.empty()) {
      std::string why;
      for (const std::string& w : seen.left_out) why += (why.empty() ? "" : "; ") + w;
      throw InputError("refine: no frame gives " +
                       std::string(last_round ? "an accepted pose" : "a pose") + " at the " +
                       std::string(r == 0 ? "starting" : "refined") +
                       " calibration, too little evidence to refit it on (" + why + ")");
    }
    left_out = std::move(seen.left_out);
    rounds.push_back(fitRound(current, spread_px, field, seen.indices, seen.frames, options));
    last_frames = std::move(seen.frames);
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
  const std::vector<Observation> all_before = flatten(first.before);
  std::vector<Observation> all_after;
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
    result.frames.push_back({last.names[k], from->start_poses[at], last.state.pose(k),
                             summarize(from->before[at], last_gate),
                             summarize(last.after[k], last_gate)});
    all_after.insert(all_after.end(), last.after[k].begin(), last.after[k].end());
  }
  result.before = summarize(all_before, last_gate);
  result.after = summarize(all_after, last_gate);
  result.by_distance = distanceBands(all_before, all_after, last_gate);
  countEvidence(all_after, last_gate, &result);
  judgeDegeneracy(field, last_frames, options, &result);
  return result;
}

namespace {

nlohmann::json poseJson(const Pose2& p) {
  return {{"x_m", p.x()}, {"y_m", p.y()}, {"theta_deg", p.theta * kDegPerRad}};
}

nlohmann::json residualsJson(const RefineResiduals& r) {
  return {{"points", r.points},
          {"median_m", r.median_m},
          {"p90_m", r.p90_m},
          {"median_px", r.median_px},
          {"within_gate", r.within_gate}};
}

}  // namespace

nlohmann::json toJson(const RefineResult& r) {
  nlohmann::json gates = nlohmann::json::array(), frames = nlohmann::json::array(),
                 bands = nlohmann::json::array();
  for (const RefineResult::Gate& g : r.gates) {
    gates.push_back({{"round", g.round},
                     {"gate_px", g.gate_px},
                     {"edges", g.edges},
                     {"steps", g.steps},
                     {"converged", g.converged},
                     {"last_step_px", g.last_step_px},
                     {"cost", g.cost}});
  }
  for (const RefinedFrame& f : r.frames) {
    frames.push_back({{"frame", f.name},
                      {"start", poseJson(f.start)},
                      {"refined", poseJson(f.refined)},
                      {"before", residualsJson(f.before)},
                      {"after", residualsJson(f.after)}});
  }
  for (const RefineDistanceBand& b : r.by_distance) {
    bands.push_back({{"from_m", b.from_m},
                     {"to_m", std::isfinite(b.to_m) ? nlohmann::json(b.to_m) : nlohmann::json()},
                     {"before", residualsJson(b.before)},
                     {"after", residualsJson(b.after)}});
  }
  const std::optional<ViewTilt>& tilt = r.calibration.tilt();
  nlohmann::json uncertainty;  // null without the jackknife
  if (r.uncertainty) {
    nlohmann::json distances = nlohmann::json::array();
    for (const RefineUncertainty::Distance& d : r.uncertainty->distances)
      distances.push_back({{"distance_m", d.distance_m}, {"sd_m", d.sd_m}});
    uncertainty = {
        {"poses", r.uncertainty->poses},
        {"center_sd_px", {r.uncertainty->center_sd_px.x(), r.uncertainty->center_sd_px.y()}},
        {"distances", distances}};
  }
  return {{"center_px", {r.calibration.center().x(), r.calibration.center().y()}},
          {"center_shift_px", {r.center_shift_px.x(), r.center_shift_px.y()}},
          {"tilt_deg",
           tilt ? nlohmann::json{tilt->about_x_rad * kDegPerRad, tilt->about_y_rad * kDegPerRad}
                : nlohmann::json()},
          {"converged", r.converged},
          {"edge_spread_px", r.edge_spread_px},
          {"left_out", r.left_out},
          {"gates", gates},
          {"before", residualsJson(r.before)},
          {"after", residualsJson(r.after)},
          {"frames", frames},
          {"by_distance", bands},
          {"distinct_poses", r.distinct_poses},
          {"far_pixels", r.far_pixels},
          {"minor_direction_share", r.minor_direction_share},
          {"degenerate", r.degenerate},
          {"uncertainty", uncertainty}};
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
