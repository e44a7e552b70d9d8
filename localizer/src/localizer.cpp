#include "omnipitch/localizer/localizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"

namespace omnipitch {
namespace {

using Clock = std::chrono::steady_clock;

// Runs f and adds its milliseconds to *ms.
template <typename F>
auto timed(double* ms, F f) {
  const auto t0 = Clock::now();
  auto result = f();
  *ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return result;
}

// A refined fit's score: its inliers less the points it puts on the field far from every
// line (the field's inside is bare floor; off the field stand walls, goals and tables).
double netScore(const ModelFit& fit) {
  return fit.inliers - (1.0 - fit.on_field_inlier_fraction) * fit.on_field;
}

// An MSL robot is black; the carpet and the lines are not.
constexpr double kOccluderGreyShare = 0.5;

double greyAt(const cv::Mat& frame, int u, int v) {
  if (frame.channels() == 1) return frame.at<std::uint8_t>(v, u);
  const cv::Vec3b& c = frame.at<cv::Vec3b>(v, u);
  return 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
}

// The median grey of every 8th pixel in both directions inside `mask` (everywhere when
// empty): the floor's brightness, as the carpet covers most of it.
double medianFloorGrey(const cv::Mat& frame, const cv::Mat& mask) {
  std::vector<double> g;
  g.reserve(static_cast<std::size_t>((frame.rows / 8 + 1) * (frame.cols / 8 + 1)));
  const bool everywhere = mask.empty();
  for (int v = 4; v < frame.rows; v += 8) {
    const std::uint8_t* in_mask = everywhere ? nullptr : mask.ptr<std::uint8_t>(v);
    for (int u = 4; u < frame.cols; u += 8) {
      if (everywhere || in_mask[u] != 0) g.push_back(greyAt(frame, u, v));
    }
  }
  return medianOrZero(std::move(g));
}

LocalizerOptions withField(LocalizerOptions o, const FieldSpec& field) {
  o.circle.radius_m = field.center_circle_radius_m;
  return o;
}

// The field `grid` was made for; InputError for no grid.
const FieldSpec& specOf(const std::shared_ptr<const NearestLineGrid>& grid) {
  if (!grid) throw InputError("localizer: no field grid given");
  return grid->model().spec();
}

}  // namespace

std::vector<Eigen::Vector2d> keptEdgePixels(const Localization& observation) {
  std::vector<Eigen::Vector2d> pixels;
  for (const HoughSegment& h : observation.hough.kept) {
    const ImageSegment& s =
        observation.segments.segments[static_cast<std::size_t>(h.floor.image_segment)];
    const std::vector<cv::Point>& points =
        observation.chains.chains[static_cast<std::size_t>(s.chain)].points;
    for (int i = s.first; i <= s.last; ++i) {
      const cv::Point& p = points[static_cast<std::size_t>(i)];
      pixels.emplace_back(p.x, p.y);
    }
  }
  return pixels;
}

cv::Mat searchMask(const RadialCalibration& calibration, cv::Size size, double rim_px,
                   double body_radius_m) {
  const double reach = calibration.maxRadiusPx();
  const double outer = rim_px > 0 ? std::min(reach, rim_px - 3.0) : reach;
  const double nearest_m = *calibration.distance(calibration.minRadiusPx());
  const double farthest_m = *calibration.distance(reach);
  if (!(body_radius_m >= 0) || !(body_radius_m < farthest_m)) {
    std::ostringstream s;
    s << "the robot's body radius " << body_radius_m
      << " m: expected >= 0 and within the calibration's reach (" << farthest_m << " m)";
    throw InputError(s.str());
  }
  const double inner = body_radius_m == 0 || body_radius_m <= nearest_m
                           ? calibration.minRadiusPx()
                           : *calibration.radiusAt(body_radius_m);
  return annulusMask(size, calibration.center(), inner, outer);
}

Localizer::Localizer(Rectifier rectifier, const FieldSpec& field, cv::Mat search_mask,
                     LocalizerOptions options)
    : Localizer(std::move(rectifier), std::make_shared<const NearestLineGrid>(FieldModel(field)),
                std::move(search_mask), std::move(options)) {}

Localizer::Localizer(Rectifier rectifier, std::shared_ptr<const NearestLineGrid> field,
                     cv::Mat search_mask, LocalizerOptions options)
    : rectifier_(std::move(rectifier)),
      options_(withField(std::move(options), specOf(field))),
      grid_(std::move(field)),
      detector_(options_.canny, std::move(search_mask)),
      model_points_(modelLinePoints(grid_->model(), options_.fit.support_step_m)) {
  options_.check();
}

bool Localizer::inClearView(const cv::Mat& frame, double floor_grey,
                            const Eigen::Vector2d& p_robot) const {
  const std::optional<Eigen::Vector2d> px = rectifier_.toPixel(p_robot);
  // Off any image (and no integer): not in view.
  if (!px || !(px->cwiseAbs().maxCoeff() < 1e6)) return false;
  const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
  const cv::Mat& mask = detector_.mask();
  if (u < 0 || v < 0 ||
      (!mask.empty() && (u >= mask.cols || v >= mask.rows || mask.at<std::uint8_t>(v, u) == 0)))
    return false;
  if (frame.empty() || u >= frame.cols || v >= frame.rows) return true;
  return greyAt(frame, u, v) >= kOccluderGreyShare * floor_grey;
}

void LocalizerOptions::check() const {
  canny.check();
  chains.check();
  segments.check();
  hough.check();
  principal.check();
  circle.check();
  pose.check();
  lines.check();
  fit.check();
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1))
    throw InputError("localizer option 'min_inlier_fraction' = " +
                     std::to_string(min_inlier_fraction) + ": expected [0, 1]");
  if (!(circle_check_votes >= 0))
    throw InputError("localizer option 'circle_check_votes' = " +
                     std::to_string(circle_check_votes) + ": expected 0 or more");
  if (!(min_line_support >= 0 && min_line_support <= 1))
    throw InputError("localizer option 'min_line_support' = " + std::to_string(min_line_support) +
                     ": expected [0, 1]");
  if (min_points_on_field < 0)
    throw InputError("localizer option 'min_points_on_field' = " +
                     std::to_string(min_points_on_field) + ": expected >= 0");
}

Localization Localizer::observe(const cv::Mat& frame) const {
  Localization r;
  r.edges = timed(&r.ms.canny, [&] { return detector_.detect(frame); });
  r.device = r.edges.device;
  r.frame = frame;
  r.chains = timed(&r.ms.chains, [&] { return parseEdgeChains(r.edges.edges, options_.chains); });
  r.segments = timed(&r.ms.segments, [&] { return segmentChains(r.chains, options_.segments); });
  r.rectified = timed(&r.ms.rectify, [&] { return rectifySegments(r.segments, rectifier_); });
  r.hough = timed(&r.ms.hough, [&] { return filterSegments(r.rectified, options_.hough); });
  return r;
}

Localization Localizer::localize(const cv::Mat& frame) const {
  Localization r = observe(frame);
  solve(&r);
  return r;
}

void Localizer::solve(Localization* observation) const {
  Localization& r = *observation;
  r.principal =
      timed(&r.ms.principal, [&] { return findPrincipalAngles(r.hough.kept, options_.principal); });
  r.circle = timed(&r.ms.circle,
                   [&] { return findCenterCircle(r.hough.kept, r.segments, options_.circle); });
  if (options_.model_fit) {
    chooseByModelFit(&r);
  } else {
    r.estimate = timed(
        &r.ms.pose, [&] { return poseFromCircle(r.hough, r.principal, r.circle, options_.pose); });
  }
  if (!r.estimate.ok && r.hough.kept.size() < 4) r.estimate.failure = PoseFailure::kTooFewSegments;
}

std::vector<Pose2> Localizer::poseHypotheses(Localization* r, std::size_t* from_circle) const {
  // The model tells the two orientations apart (the field is longer than wide), so the
  // center line (stage 7) need not be found, which a far circle's few coarse segments
  // rarely allow.
  std::vector<Pose2> poses;
  timed(&r->ms.pose, [&] {
    for (const CircleCluster& c : r->circle.clusters) {
      for (const double axis : {r->principal.angle_rad, r->principal.angle_rad + M_PI / 2})
        poses.push_back(poseFromCenterAndAxis(c.center_m, axis));
    }
    return 0;
  });
  *from_circle = poses.size();
  const std::vector<Pose2> from_lines = timed(&r->ms.lines, [&] {
    return lineHypotheses(r->hough.kept, r->principal, grid_->model(), options_.lines);
  });
  poses.insert(poses.end(), from_lines.begin(), from_lines.end());
  return poses;
}

std::size_t Localizer::fitBest(Localization* r, const std::vector<Pose2>& poses,
                               std::size_t from_circle, double floor_grey, bool* weighed) const {
  // Score them all on a coarse sampling, refine the best few on the fine one.
  const std::vector<Eigen::Vector2d> coarse_points =
      samplePoints(r->hough.kept, options_.fit.coarse_sample_step_m);
  const std::vector<int> coarse_inliers = countInliers(coarse_points, *grid_, poses, options_.fit);
  for (std::size_t i = 0; i < poses.size(); ++i)
    r->hypotheses.push_back({poses[i], i < from_circle, coarse_inliers[i]});
  std::stable_sort(r->hypotheses.begin(), r->hypotheses.end(), [](const auto& a, const auto& b) {
    return a.coarse_inliers > b.coarse_inliers;
  });
  const std::vector<Eigen::Vector2d> points =
      samplePoints(r->hough.kept, options_.fit.sample_step_m);
  const std::size_t most = std::min(
      r->hypotheses.size(),
      static_cast<std::size_t>(options_.fit.refined_hypotheses + options_.fit.fallback_hypotheses));
  std::size_t refined = 0;
  bool judged = false;  // r->estimate, r->support and r->beyond are r->fit's
  for (std::size_t k = 0; k < most; ++k) {
    // A runner-up far behind on the coarse score is not worth refining.
    if (k > 0 && r->hypotheses[k].coarse_inliers <
                     options_.fit.runner_up_share * r->hypotheses[0].coarse_inliers)
      break;
    // Past the first few, only while the best so far would be refused (before the lines
    // near the robot are admitted below).
    if (k >= static_cast<std::size_t>(options_.fit.refined_hypotheses)) {
      if (!judged) {
        weighEvidence(r, floor_grey);
        judgeFit(r);
        judged = true;
      }
      if (r->estimate.ok) break;
    }
    const Pose2& start = r->hypotheses[k].field_from_robot;
    ModelFit fit = fitFieldModel(points, *grid_, start, options_.fit);
    if (!fieldFits(fit) && options_.fit.hypothesis_capture_m > 0) {
      ModelFit captured =
          fitFieldModel(points, *grid_, start, options_.fit, options_.fit.hypothesis_capture_m);
      if (netScore(captured) > netScore(fit)) fit = std::move(captured);
    }
    ++refined;
    // Refined, by inliers less the points put on the field's empty floor: near a corner
    // the right pose leaves much of what is seen (walls, goals) off the field, and a wrong
    // one that lays those lines over the field's had more inliers (on the lab's carpet
    // camera, 12 of 200 frames were refused so, the right hypothesis ranked third to
    // ninth, its coarse score a third to nine tenths of the best's).
    if (k > 0 && netScore(fit) <= netScore(r->fit)) continue;
    r->fit = std::move(fit);
    judged = false;
  }
  if (refined > 0 && options_.near_lines) {
    r->near_lines = admitNearLines(&r->hough, *grid_, r->fit.field_from_robot, options_.fit);
    if (r->near_lines > 0) {
      r->fit = fitFieldModel(samplePoints(r->hough.kept, options_.fit.sample_step_m), *grid_,
                             r->fit.field_from_robot, options_.fit);
      judged = false;
    }
  }
  *weighed = judged;
  return refined;
}

void Localizer::chooseByModelFit(Localization* r) const {
  if (!r->principal.ok) {
    r->estimate.failure = PoseFailure::kNoPrincipalAngle;
    return;
  }
  std::size_t from_circle = 0;
  const std::vector<Pose2> poses = poseHypotheses(r, &from_circle);
  const auto t0 = Clock::now();
  const double floor_grey = poses.empty() ? 0.0 : medianFloorGrey(r->frame, detector_.mask());
  bool weighed = false;
  const std::size_t refined = fitBest(r, poses, from_circle, floor_grey, &weighed);
  if (refined > 0 && !weighed) weighEvidence(r, floor_grey);
  r->ms.fit = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (refined == 0) {
    r->estimate.failure = PoseFailure::kNoHypothesis;
    return;
  }
  judgeFit(r);
}

void Localizer::weighEvidence(Localization* r, double floor_grey) const {
  r->support = lineSupport(
      model_points_, r->hough.kept, r->fit.field_from_robot,
      [&](const Eigen::Vector2d& p) { return inClearView(r->frame, floor_grey, p); },
      options_.hough.min_line_distance_m, options_.fit);
  r->beyond = linesBeyondField(r->hough.kept, *grid_, r->fit.field_from_robot, options_.fit);
}

bool Localizer::fieldFits(const ModelFit& fit) const {
  return fit.on_field >= options_.min_points_on_field &&
         fit.on_field_inlier_fraction >= options_.min_inlier_fraction;
}

bool Localizer::circleOnModel(const Localization& r) const {
  if (options_.circle_check_votes == 0 || !r.circle.ok ||
      r.circle.votes < options_.circle_check_votes ||
      options_.circle.radius_tolerance_m >= kCircleCheckMaxTolerance * options_.circle.radius_m)
    return true;
  const Eigen::Vector2d center = r.fit.field_from_robot * r.circle.center_m;
  const FieldModel& model = grid_->model();
  return std::any_of(model.elements().begin(), model.elements().end(), [&](const LineElement& e) {
    const Arc* arc = std::get_if<Arc>(&e.shape);
    return arc &&
           std::abs(arc->radius_m - options_.circle.radius_m) <=
               options_.circle.radius_tolerance_m &&
           (arc->center - center).norm() < kCircleOnArcM;
  });
}

void Localizer::judgeFit(Localization* r) const {
  PoseEstimate& best = r->estimate;
  // The points on the field decide first; lines on the run-off around it then count
  // against a pose that the field alone would take.
  const double on_field_inliers = r->fit.on_field_inlier_fraction * r->fit.on_field;
  const double confidence =
      r->fit.on_field > 0 ? on_field_inliers / (r->fit.on_field + r->beyond.points) : 0.0;
  // A robot stands on its field's surroundings: with a calibration center 20 px off, one
  // frame of standard.json in 1217 fitted the field's lines 1.7 m beyond a goal line (its
  // run-off 1.5 m) and passed every other check (its confidence 0.91).
  const bool on_surroundings = withinSurroundings(grid_->model().spec(), r->fit.field_from_robot.t);
  const bool field_fits = fieldFits(r->fit);
  const bool nothing_beyond = confidence >= options_.min_inlier_fraction;
  const bool lines_seen = r->support.share >= options_.min_line_support;
  const bool circle_fits = circleOnModel(*r);
  best.ok = on_surroundings && field_fits && nothing_beyond && lines_seen && circle_fits;
  best.failure = best.ok            ? PoseFailure::kNone
                 : !on_surroundings ? PoseFailure::kOffField
                 : !field_fits      ? PoseFailure::kPoorModelFit
                 : !nothing_beyond  ? PoseFailure::kLinesBeyondField
                 : !lines_seen      ? PoseFailure::kUnseenLines
                                    : PoseFailure::kCircleOffField;
  best.field_from_robot = r->fit.field_from_robot;
  best.twin = best.field_from_robot.centerTwin();
  best.confidence = confidence;
}

}  // namespace omnipitch
