#include "omnipitch/localizer/model_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <variant>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

struct Score {
  int inliers = 0;
  double inlier_ss = 0.0;  // sum of the inliers' squared distances
  // MSAC: each point's squared distance over its tolerance squared, 1 at most (an outlier
  // costs 1): the inliers' fit and their count in one number.
  double cost = 0.0;
};

// Of two poses along one refinement, the better fit. Counting inliers alone kept the
// starting pose of a hypothesis grid 7 cm off, because the refined one, 0.6 cm from the
// truth, had lost 3 of 394 points at the tolerance's edge.
bool better(const Score& a, const Score& b) { return a.cost < b.cost; }

// Each point's inlier tolerance squared: the floor's resolution coarsens with range.
std::vector<double> squaredTolerances(const std::vector<Eigen::Vector2d>& points,
                                      const ModelFitOptions& o) {
  std::vector<double> tol2;
  tol2.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    const double tol = o.inlierToleranceM(p.norm());
    tol2.push_back(tol * tol);
  }
  return tol2;
}

// Each point's weight in the refinement with weight_px set (ModelFitOptions::weight_px):
// 1 / the larger of its tolerance squared (`tol2`) and weight_px pixels of the floor at its
// range, squared. Empty when weight_px is 0: evaluate() then weighs by 1 / tol2.
std::vector<double> refinementWeights(const std::vector<Eigen::Vector2d>& points,
                                      const std::vector<double>& tol2, const ModelFitOptions& o) {
  std::vector<double> weights;
  if (!(o.weight_px > 0)) return weights;
  weights.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double px = o.weight_px * o.floorPerPxAt(points[i].norm());
    weights.push_back(1.0 / std::max(tol2[i], px * px));
  }
  return weights;
}

// Marks a point off the nearest-line grid in evaluate()'s squared distances.
constexpr double kOffGrid = -1.0;

// One pass over the points at `pose`: its score and, if asked, the Gauss-Newton normal
// equations of the inliers' distances to their nearest centerline, each weighted by
// 1 / tolerance^2 (`tol2`, squaredTolerances), or by `weights` (refinementWeights) when
// given. The distance's gradient is the unit vector n from the nearest centerline point to
// q = R p + t, so d dist / d(t, theta) = (n, n . perp(q - t)); the residual is the distance
// less `edge_m` (ModelFitOptions::edge_share), the paint's edge from its centerline. `d2_out`, if
// given: each point's squared distance to its nearest centerline, kOffGrid off the grid.
Score evaluate(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& tol2,
               const NearestLineGrid& model, const Pose2& pose, Eigen::Matrix3d* jtj,
               Eigen::Vector3d* jtr, std::vector<double>* d2_out = nullptr,
               const std::vector<double>* weights = nullptr, double edge_m = 0.0) {
  Score s;
  const PointMap to_field(pose);
  if (d2_out != nullptr) d2_out->resize(points.size());
  // In blocks: every point's cell first, then the measures (NearestLineGrid::cellEntry).
  constexpr std::size_t kBlock = 32;
  Eigen::Vector2d field[kBlock];
  std::uint64_t cells[kBlock];
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const std::size_t n = std::min(kBlock, points.size() - begin);
    for (std::size_t k = 0; k < n; ++k) {
      field[k] = to_field(points[begin + k]);
      cells[k] = model.cellEntry(field[k]);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = begin + k;
      // Off the grid a point is metres from every line: an outlier, not worth the search.
      if (cells[k] == NearestLineGrid::kOffGridEntry) {
        s.cost += 1.0;
        if (d2_out != nullptr) (*d2_out)[i] = kOffGrid;
        continue;
      }
      const Eigen::Vector2d& q = field[k];
      const Eigen::Vector2d v = q - model.nearestInCell(cells[k], q);
      const double d2 = v.squaredNorm();
      if (d2_out != nullptr) (*d2_out)[i] = d2;
      s.cost += std::min(d2 / tol2[i], 1.0);
      if (d2 > tol2[i]) continue;
      ++s.inliers;
      s.inlier_ss += d2;
      if (jtj == nullptr || d2 < 1e-24) continue;
      const double d = std::sqrt(d2);
      const Eigen::Vector2d nv = v / d;
      const Eigen::Vector2d r = q - pose.t;
      const Eigen::Vector3d j(nv.x(), nv.y(), nv.y() * r.x() - nv.x() * r.y());
      const double w = weights != nullptr ? (*weights)[i] : 1.0 / tol2[i];
      *jtj += w * j * j.transpose();
      *jtr += w * j * (d - edge_m);
    }
  }
  return s;
}

}  // namespace

double ModelFitOptions::floorPerPxAt(double range_m) const {
  if (floor_per_px_m.empty()) return 0.0;
  const double at = std::max(0.0, range_m) / kFloorPerPxStepM;
  // Compared before the cast: a double beyond size_t's range does not convert.
  if (!(at < static_cast<double>(floor_per_px_m.size() - 1))) return floor_per_px_m.back();
  const std::size_t i = static_cast<std::size_t>(at);
  return floor_per_px_m[i] + (floor_per_px_m[i + 1] - floor_per_px_m[i]) * (at - i);
}

void ModelFitOptions::check() const {
  std::ostringstream s;
  if (!(sample_step_m > 0))
    s << "'sample_step_m' = " << sample_step_m << ": expected > 0";
  else if (!(inlier_base_m > 0))
    s << "'inlier_base_m' = " << inlier_base_m << ": expected > 0";
  else if (!(inlier_per_m >= 0))
    s << "'inlier_per_m' = " << inlier_per_m << ": expected >= 0";
  else if (!(calibration_sd_factor >= 0 && calibration_sd_factor <= 10))
    s << "'calibration_sd_factor' = " << calibration_sd_factor << ": expected 0 .. 10";
  else if (!(inlier_px >= 0 && inlier_px <= 20))
    s << "'inlier_px' = " << inlier_px << ": expected 0 .. 20";
  else if (!(refine_inlier_px >= 0 && refine_inlier_px <= 20))
    s << "'refine_inlier_px' = " << refine_inlier_px << ": expected 0 .. 20";
  else if (!(weight_px >= 0 && weight_px <= 100))
    s << "'weight_px' = " << weight_px << ": expected 0 .. 100";
  else if (!(edge_share >= 0 && edge_share <= 1))
    s << "'edge_share' = " << edge_share << ": expected 0 .. 1";
  else if (std::any_of(floor_per_px_m.begin(), floor_per_px_m.end(),
                       [](double m) { return !(m >= 0 && m <= 10); }))
    s << "'floor_per_px_m': expected every entry 0 .. 10 m";
  else if (!(coarse_sample_step_m > 0))
    s << "'coarse_sample_step_m' = " << coarse_sample_step_m << ": expected > 0";
  else if (refined_hypotheses < 1)
    s << "'refined_hypotheses' = " << refined_hypotheses << ": expected >= 1";
  else if (fallback_hypotheses < 0)
    s << "'fallback_hypotheses' = " << fallback_hypotheses << ": expected >= 0";
  else if (!(runner_up_share >= 0 && runner_up_share <= 1))
    s << "'runner_up_share' = " << runner_up_share << ": expected [0, 1]";
  else if (!(hypothesis_capture_m >= 0))
    s << "'hypothesis_capture_m' = " << hypothesis_capture_m << ": expected >= 0";
  else if (iterations < 0)
    s << "'iterations' = " << iterations << ": expected >= 0";
  else if (!(support_step_m > 0))
    s << "'support_step_m' = " << support_step_m << ": expected > 0";
  else if (!(support_range_m > 0))
    s << "'support_range_m' = " << support_range_m << ": expected > 0";
  else if (!(support_angle_deg >= 0 && support_angle_deg <= 90))
    s << "'support_angle_deg' = " << support_angle_deg << ": expected [0, 90]";
  if (!s.str().empty()) throw InputError("model fit option " + s.str());
}

LinesBeyond linesBeyondField(const std::vector<HoughSegment>& kept, const NearestLineGrid& model,
                             const Pose2& field_from_robot, const ModelFitOptions& o,
                             double max_turn_deg) {
  const FieldSpec& f = model.model().spec();
  const double lx = f.length_m / 2, ly = f.width_m / 2;
  const double hx = lx + kOnFieldMarginM, hy = ly + kOnFieldMarginM;
  const double bx = lx + f.border_m, by = ly + f.border_m;
  const PointMap to_field(field_from_robot);
  LinesBeyond out;
  std::vector<double> outside;
  std::array<int, 4> by_side{};  // +x, -x, +y, -y
  for (const HoughSegment& s : kept) {
    const Eigen::Vector2d a = to_field(s.floor.a_m), b = to_field(s.floor.b_m);
    const double angle = std::atan2(b.y() - a.y(), b.x() - a.x());
    // Along x or y: the angle modulo a quarter turn is near 0.
    const double turn = std::abs(wrapAngle(4 * angle)) / 4;
    if (turn > max_turn_deg * kRadPerDeg) continue;
    for (const Eigen::Vector2d& p : samplePoints({s}, o.sample_step_m)) {
      const Eigen::Vector2d q = to_field(p);
      const bool on_field = std::abs(q.x()) <= hx && std::abs(q.y()) <= hy;
      const bool on_border = std::abs(q.x()) <= bx && std::abs(q.y()) <= by;
      if (on_field || !on_border) continue;
      const double tolerance = o.evidenceToleranceM(p.norm());
      if (model.distanceToNearestLine(q) <= tolerance) continue;
      const double beyond_x = std::abs(q.x()) - lx, beyond_y = std::abs(q.y()) - ly;
      // On a declared edge of the run-off (the carpet's, tape): expected there.
      const double out = std::max(beyond_x, beyond_y);
      if (std::any_of(f.run_off_edges_m.begin(), f.run_off_edges_m.end(),
                      [&](double edge) { return std::abs(out - edge) <= tolerance; }))
        continue;
      outside.push_back(out);
      ++by_side[beyond_x >= beyond_y ? (q.x() > 0 ? 0 : 1) : (q.y() > 0 ? 2 : 3)];
    }
  }
  out.points = static_cast<int>(outside.size());
  if (out.points == 0) return out;
  out.median_outside_m = medianOrZero(outside);
  static const char* const kSides[4] = {"+x goal line", "-x goal line", "+y touch line",
                                        "-y touch line"};
  out.side = kSides[std::max_element(by_side.begin(), by_side.end()) - by_side.begin()];
  return out;
}

int admitNearLines(HoughSegments* hough, const NearestLineGrid& model,
                   const Pose2& field_from_robot, const ModelFitOptions& o) {
  const double max_turn = o.support_angle_deg * kRadPerDeg;
  const PointMap to_field(field_from_robot);
  const auto on_a_line = [&](const HoughSegment& s) {
    const auto near = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d q = to_field(p);
      return model.covers(q) && model.distanceToNearestLine(q) <= o.inlierToleranceM(p.norm());
    };
    if (!near(s.floor.a_m) || !near(s.floor.b_m)) return false;
    for (const Eigen::Vector2d& p : samplePoints({s}, o.sample_step_m))
      if (!near(p)) return false;
    // One line all along, not a crossing: the ends' nearest centerline points run the
    // segment's way.
    const Eigen::Vector2d a = model.nearestCenterlinePoint(to_field(s.floor.a_m));
    const Eigen::Vector2d b = model.nearestCenterlinePoint(to_field(s.floor.b_m));
    const Eigen::Vector2d along = field_from_robot.rotation() * (s.floor.b_m - s.floor.a_m);
    const Eigen::Vector2d d = b - a;
    if (!(d.norm() >= 0.5 * s.length_m)) return false;
    const double turn =
        std::abs(wrapAngle(2 * (std::atan2(d.y(), d.x()) - std::atan2(along.y(), along.x())))) / 2;
    return turn <= max_turn;
  };
  int admitted = 0;
  std::vector<std::pair<HoughSegment, HoughRejection>> still;
  for (const auto& [s, why] : hough->rejected) {
    if (why == HoughRejection::kThroughRobot && on_a_line(s)) {
      hough->kept.push_back(s);
      ++admitted;
    } else {
      still.emplace_back(s, why);
    }
  }
  hough->rejected = std::move(still);
  return admitted;
}

std::vector<ModelLinePoint> modelLinePoints(const FieldModel& model, double step_m) {
  std::vector<ModelLinePoint> out;
  for (const LineElement& e : model.elements()) {
    if (const auto* s = std::get_if<Segment>(&e.shape)) {
      const Eigen::Vector2d d = s->b - s->a;
      const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step_m)));
      const double direction = std::atan2(d.y(), d.x());
      for (int i = 0; i < n; ++i) out.push_back({s->a + (i + 0.5) / n * d, direction});
    } else if (const auto* a = std::get_if<Arc>(&e.shape)) {
      const int n = std::max(1, static_cast<int>(std::ceil(a->radius_m * a->sweep_rad / step_m)));
      for (int i = 0; i < n; ++i) {
        const double phi = a->start_rad + (i + 0.5) / n * a->sweep_rad;
        out.push_back({a->center + a->radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi)),
                       phi + M_PI / 2});
      }
    }
  }
  return out;
}

LineSupport lineSupport(const std::vector<ModelLinePoint>& model_points,
                        const std::vector<HoughSegment>& kept, const Pose2& field_from_robot,
                        const std::function<bool(const Eigen::Vector2d&)>& in_view,
                        double min_line_distance_m, const ModelFitOptions& o) {
  LineSupport s;
  const PointMap to_robot(field_from_robot.inverse());
  // Two lines meet within the support angle when |cos| of the angle between them is at
  // least its cosine (directions modulo pi).
  const double min_cos = std::cos(o.support_angle_deg * kRadPerDeg);
  std::vector<Eigen::Vector2d> kept_directions;
  kept_directions.reserve(kept.size());
  for (const HoughSegment& h : kept)
    kept_directions.emplace_back(std::cos(h.angle_rad), std::sin(h.angle_rad));
  for (const ModelLinePoint& m : model_points) {
    const Eigen::Vector2d p = to_robot(m.p);
    const double range = p.norm();
    if (range > o.support_range_m) continue;
    const double direction = m.direction_rad - field_from_robot.theta;
    const Eigen::Vector2d u(std::cos(direction), std::sin(direction));
    if (std::abs(u.x() * p.y() - u.y() * p.x()) < min_line_distance_m || !in_view(p)) continue;
    ++s.in_view;
    const double tol = o.evidenceToleranceM(range);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const HoughSegment& h = kept[k];
      if (std::abs(u.dot(kept_directions[k])) >= min_cos &&
          (closestOnSegment(h.floor.a_m, h.floor.b_m, p) - p).norm() <= tol) {
        ++s.supported;
        break;
      }
    }
  }
  s.share = s.in_view > 0 ? static_cast<double>(s.supported) / s.in_view : 0.0;
  return s;
}

std::vector<Eigen::Vector2d> samplePoints(const std::vector<HoughSegment>& kept,
                                          double sample_step_m) {
  std::vector<Eigen::Vector2d> points;
  for (const HoughSegment& s : kept) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.length_m / sample_step_m)));
    for (int i = 0; i < n; ++i) {
      const double u = (i + 0.5) / n;
      points.push_back((1.0 - u) * s.floor.a_m + u * s.floor.b_m);
    }
  }
  return points;
}

std::vector<int> countInliers(const std::vector<Eigen::Vector2d>& points,
                              const NearestLineGrid& model, const std::vector<Pose2>& poses,
                              const ModelFitOptions& options) {
  const std::vector<double> tol2 = squaredTolerances(points, options);
  std::vector<int> counts;
  counts.reserve(poses.size());
  for (const Pose2& pose : poses)
    counts.push_back(evaluate(points, tol2, model, pose, nullptr, nullptr).inliers);
  return counts;
}

namespace {

// A refinement's outcome: the best pose met and what fitFieldModel reports of it.
struct Refinement {
  Pose2 pose;
  Score score;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  std::vector<double> d2;  // each point's squared distance at the pose (evaluate())
};

// Gauss-Newton from `initial`, each pass on the inliers within `tol2`; the pose kept is
// the best scored.
Refinement gaussNewton(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& tol2,
                       const NearestLineGrid& model, const Pose2& initial, int passes,
                       const std::vector<double>* weights = nullptr, double edge_m = 0.0) {
  Refinement best;
  Pose2 pose = initial;
  std::vector<double> pass_d2;
  for (int it = 0; it < passes; ++it) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    const bool last = it + 1 == passes;
    const Score s = evaluate(points, tol2, model, pose, &jtj, &jtr, &pass_d2, weights, edge_m);
    if (it == 0 || better(s, best.score)) {
      best.pose = pose;
      best.score = s;
      best.information = jtj;
      best.d2.swap(pass_d2);
    }
    if (last) break;
    // A lone direction of lines (all parallel) leaves the fit free along them: the
    // damping keeps the step there at zero instead of at noise.
    jtj += 1e-6 * jtj.trace() * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d step = jtj.ldlt().solve(-jtr);
    if (!step.allFinite()) break;
    pose = Pose2(pose.x() + step.x(), pose.y() + step.y(), pose.theta + step.z());
    // Converged: a tenth of a millimetre and a thousandth of a degree; one more pass scores it.
    if (step.head<2>().norm() < 1e-4 && std::abs(step.z()) < 2e-5) it = passes - 2;
  }
  return best;
}

}  // namespace

ModelFit fitFieldModel(const std::vector<Eigen::Vector2d>& points, const NearestLineGrid& model,
                       const Pose2& initial, const ModelFitOptions& options, double capture_m) {
  options.check();
  const std::vector<double> tol2 = squaredTolerances(points, options);
  const int passes = options.refine ? options.iterations + 1 : 1;
  Pose2 start = initial;
  if (options.refine && capture_m > 0) {
    // A start as far off as the tolerance has few inliers, and the lines they lie on pull
    // it nowhere: a refinement at tolerances capture_m wider draws it in first.
    std::vector<double> wide2(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double wide = options.inlierToleranceM(points[i].norm()) + capture_m;
      wide2[i] = wide * wide;
    }
    start = gaussNewton(points, wide2, model, initial, passes).pose;
  }
  const std::vector<double> weights = refinementWeights(points, tol2, options);
  const double edge_m = options.edge_share * model.model().spec().line_width_m / 2;
  const Refinement r =
      gaussNewton(points, tol2, model, start, passes, weights.empty() ? nullptr : &weights, edge_m);
  ModelFit fit;
  fit.field_from_robot = Pose2(r.pose.x(), r.pose.y(), wrapAngle(r.pose.theta));
  fit.points = static_cast<int>(points.size());
  fit.inliers = r.score.inliers;
  fit.inlier_fraction = points.empty() ? 0.0 : static_cast<double>(fit.inliers) / fit.points;
  fit.inlier_rms_m = fit.inliers > 0 ? std::sqrt(r.score.inlier_ss / fit.inliers) : 0.0;
  fit.information = r.information;
  const FieldSpec& f = model.model().spec();
  const double hx = f.length_m / 2 + kOnFieldMarginM, hy = f.width_m / 2 + kOnFieldMarginM;
  std::vector<double> d;
  d.reserve(points.size());
  int on_field_inliers = 0;
  const PointMap to_field(r.pose);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& p = points[i];
    const Eigen::Vector2d q = to_field(p);
    if (std::abs(q.x()) > hx || std::abs(q.y()) > hy) continue;
    d.push_back(r.d2[i] != kOffGrid ? std::sqrt(r.d2[i]) : model.distanceToNearestLine(q));
    on_field_inliers += d.back() <= options.evidenceToleranceM(p.norm());
  }
  fit.on_field = static_cast<int>(d.size());
  fit.on_field_inlier_fraction =
      d.empty() ? 0.0 : static_cast<double>(on_field_inliers) / static_cast<double>(d.size());
  if (!d.empty()) {
    fit.median_distance_m = quantile(d, 0.5);
    fit.p90_distance_m = quantile(d, 0.9);
    fit.within_15cm =
        static_cast<double>(std::count_if(d.begin(), d.end(), [](double m) { return m <= 0.15; })) /
        static_cast<double>(d.size());
  }
  return fit;
}

}  // namespace omnipitch
