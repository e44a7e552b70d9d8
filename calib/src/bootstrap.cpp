#include "omnipitch/calib/bootstrap.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/core/optim.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <tuple>
#include <utility>

#include "omnipitch/calib/localizing_observer.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/text.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/field/nearest_line_grid.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/localizer/search_mask.hpp"

namespace omnipitch {

void BootstrapOptions::check() const {
  const auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("bootstrap option " + what);
  };
  need(!families.empty(), "families: expected at least one radial law");
  need(horizon_steps >= 2 && horizon_steps <= 100,
       printed("horizon_steps %d: expected 2 .. 100", horizon_steps));
  need(min_horizon > 0.5 && max_horizon > min_horizon && max_horizon <= 20,
       printed("horizon %g .. %g: expected 0.5 < min < max <= 20 rims", min_horizon, max_horizon));
  need(shape_steps >= 2 && shape_steps <= 100,
       printed("shape_steps %d: expected 2 .. 100", shape_steps));
  need(scale_candidates >= 1 && scale_candidates <= 50,
       printed("scale_candidates %d: expected 1 .. 50", scale_candidates));
  need(scale_steps >= 2 && scale_steps <= 200,
       printed("scale_steps %d: expected 2 .. 200", scale_steps));
  need(min_scale_m > 0 && max_scale_m > min_scale_m && max_scale_m <= 20,
       printed("scale %g .. %g m: expected 0 < min < max <= 20", min_scale_m, max_scale_m));
  need(min_height_m > 0 && max_height_m > min_height_m && max_height_m <= 20,
       printed("height %g .. %g m: expected 0 < min < max <= 20", min_height_m, max_height_m));
  need(polish_candidates >= 1 && polish_candidates <= 10,
       printed("polish_candidates %d: expected 1 .. 10", polish_candidates));
  need(polish_evaluations >= 0 && polish_evaluations <= 1000,
       printed("polish_evaluations %d: expected 0 .. 1000", polish_evaluations));
  need(inner_share >= 0 && inner_share < 0.9,
       printed("inner_share %g: expected 0 .. 0.9", inner_share));
  need(degree == kAutoDegree || (degree >= 2 && degree <= 12),
       printed("degree %d: expected 2 .. 12, or %d (chosen by the frames)", degree, kAutoDegree));
  localizer.check();
  refine.check();
  mirror.check();
}

namespace {

// A frame and its line segments (Canny, chains, segments: no calibration needed).
struct FrameEdges {
  cv::Mat frame;
  LineSegments segments;
};

// Step 2's score of `law` (its scale A bends nothing): how well the frames' straight image
// segments (the localizer's, Ramer-Douglas-Peucker pieces of the edge chains), mapped to
// the floor, line up with two perpendicular directions, frame by frame (the field's axes
// in the robot frame). Each segment weighs its length in pixels, which no law changes;
// its floor direction, modulo 90 degrees, votes into bins of kBinDeg, and the frame's
// share is the weight within kWindowBins bins (+-1 degree) of the best direction over all the
// weight (a segment the law cannot map counts against it). At the right law the lines' segments
// agree to a degree; a wrong one bends every line, each segment of it turned another way.
constexpr double kBinDeg = 0.25;
constexpr int kWindowBins = 4;  // +-1 degree

double alignment(const RadialLaw& law, const std::vector<FrameEdges>& frames,
                 const Eigen::Vector2d& center) {
  constexpr int kBins = static_cast<int>(90 / kBinDeg);
  std::vector<double> bins(kBins);
  double sum = 0;
  for (const FrameEdges& f : frames) {
    std::fill(bins.begin(), bins.end(), 0.0);
    double total = 0;
    const auto floorAt = [&](const Eigen::Vector2d& pixel) -> std::optional<Eigen::Vector2d> {
      const Eigen::Vector2d p = pixel - center;
      const double rho = p.norm();
      const std::optional<double> d = law.distance(rho);
      if (!d || !(rho > 0)) return std::nullopt;
      return Eigen::Vector2d(*d / rho * p);
    };
    for (const ImageSegment& s : f.segments.segments) {
      const double weight = (s.b_px - s.a_px).norm();
      total += weight;
      const std::optional<Eigen::Vector2d> a = floorAt(s.a_px), b = floorAt(s.b_px);
      if (!a || !b) continue;
      const Eigen::Vector2d v = *b - *a;
      double deg = std::atan2(v.y(), v.x()) * 180 / M_PI;
      deg = std::fmod(std::fmod(deg, 90.0) + 90.0, 90.0);
      bins[static_cast<std::size_t>(std::min(kBins - 1, static_cast<int>(deg / kBinDeg)))] +=
          weight;
    }
    if (!(total > 0)) continue;
    double best = 0;
    for (int i = 0; i < kBins; ++i) {
      double window = 0;
      for (int k = -kWindowBins; k <= kWindowBins; ++k)
        window += bins[static_cast<std::size_t>((i + k + kBins) % kBins)];
      best = std::max(best, window);
    }
    sum += best / total;
  }
  return frames.empty() ? 0 : sum / static_cast<double>(frames.size());
}

double geometric(double lo, double hi, int i, int steps) {
  return lo * std::pow(hi / lo, static_cast<double>(i) / (steps - 1));
}

// Every shape of `family` on the grid, with A = 1 m, its horizon at k rims.
std::vector<RadialLaw> shapeGrid(RadialLawFamily family, double rim_px, const BootstrapOptions& o) {
  std::vector<RadialLaw> laws;
  const auto add = [&](double shape, double scale_px) {
    RadialLaw law;
    law.family = family;
    law.shape = shape;
    law.scale_px = scale_px;
    laws.push_back(law);
  };
  for (int i = 0; i < o.horizon_steps; ++i) {
    const double horizon = rim_px * geometric(o.min_horizon, o.max_horizon, i, o.horizon_steps);
    switch (family) {
      case RadialLawFamily::kHyperbolic:  // xi 0.1 .. 0.95
        for (int j = 0; j < o.shape_steps; ++j) {
          const double xi = 0.1 + 0.85 * j / (o.shape_steps - 1);
          add(xi, xi * horizon);
        }
        break;
      case RadialLawFamily::kEquiangular:  // gain 0.5 .. 10
        for (int j = 0; j < o.shape_steps; ++j) {
          const double gain = geometric(0.5, 10, j, o.shape_steps);
          add(gain, horizon / std::tan(M_PI / (2 * (1 + gain))));
        }
        break;
      case RadialLawFamily::kTangent:
        add(0, horizon / (M_PI / 2));
        break;
      case RadialLawFamily::kCubic:  // no horizon: one row of shapes, x = rho / rim
        if (i == 0)
          for (int j = 0; j < o.shape_steps; ++j)
            add(geometric(0.05, 20, j, o.shape_steps), rim_px);
        break;
    }
  }
  return laws;
}

// Step 3's score of a calibration: every frame localized at it.
LawCandidate fieldScore(const LawCandidate& shape, const CalibrationFit& fit,
                        const std::vector<FrameEdges>& frames,
                        const std::shared_ptr<const NearestLineGrid>& field, const cv::Mat& mask,
                        const LocalizerOptions& options) {
  LawCandidate c = shape;
  const Rectifier rectifier = Rectifier::fromCalibration(fit.calibration);
  const Localizer localizer(rectifier, field, mask, calibratedOptions(fit.calibration, options));
  for (const FrameEdges& f : frames) {
    Localization r;  // what solve() reads: the frame, its segments and their Hough filter
    r.frame = f.frame;
    r.segments = f.segments;
    r.rectified = rectifySegments(r.segments, rectifier);
    r.hough = filterSegments(r.rectified, options.hough);
    localizer.solve(&r);
    if (r.hypotheses.empty()) continue;
    c.field_score += r.fit.inlier_fraction;
    if (r.estimate.ok) ++c.posed;
  }
  return c;
}

// A law moved continuously by the downhill simplex (cv::DownhillSolver) to the highest
// `score`: the grid of steps 2 and 3 is coarse, and the score peaks narrowly. It moves
// log A, log B and the shape where the family has them (the tangent law has no shape, and
// the cubic's B only scales its shape); a law out of its family's range, or at a height
// out of the options' (scaleIsHeight), scores nothing.
class LawClimb : public cv::MinProblemSolver::Function {
 public:
  LawClimb(const RadialLaw& start, double min_height_m, double max_height_m,
           std::function<double(const RadialLaw&)> score)
      : start_(start),
        min_height_m_(min_height_m),
        max_height_m_(max_height_m),
        score_(std::move(score)) {}

  int getDims() const override { return 1 + movesPixelScale() + movesShape(); }
  double calc(const double* x) const override {
    const std::optional<RadialLaw> law = lawAt(x);
    return law ? -score_(*law) : 0.0;
  }
  /// The law at x (getDims() values); none out of its family's range.
  std::optional<RadialLaw> lawAt(const double* x) const {
    RadialLaw law = start_;
    int i = 0;
    law.scale_m = start_.scale_m * std::exp(x[i++]);
    if (movesPixelScale()) law.scale_px = start_.scale_px * std::exp(x[i++]);
    if (movesShape()) law.shape = start_.shape + x[i];
    const bool in_family = law.family == RadialLawFamily::kHyperbolic
                               ? law.shape > 0 && law.shape < 1
                               : law.shape > 0 || !movesShape();
    const bool height_out = scaleIsHeight(law.family) &&
                            !(law.scale_m >= min_height_m_ && law.scale_m <= max_height_m_);
    if (!in_family || height_out || !(law.scale_m > 0) || !(law.scale_px > 0)) return std::nullopt;
    return law;
  }
  /// The simplex's first step: 10 % of A, 2 % of B, a tenth of the shape.
  cv::Mat initialStep() const {
    cv::Mat step(1, getDims(), CV_64F);
    int i = 0;
    step.at<double>(i++) = 0.1;
    if (movesPixelScale()) step.at<double>(i++) = 0.02;
    if (movesShape()) step.at<double>(i) = 0.1 * start_.shape;
    return step;
  }

 private:
  bool movesPixelScale() const { return start_.family != RadialLawFamily::kCubic; }
  bool movesShape() const { return start_.family != RadialLawFamily::kTangent; }

  RadialLaw start_;
  double min_height_m_, max_height_m_;
  std::function<double(const RadialLaw&)> score_;
};

// The law where LawClimb from `start` ended, within `evaluations` scores.
RadialLaw climb(const RadialLaw& start, int evaluations, double min_height_m, double max_height_m,
                const std::function<double(const RadialLaw&)>& score) {
  const cv::Ptr<LawClimb> f = cv::makePtr<LawClimb>(start, min_height_m, max_height_m, score);
  if (evaluations == 0) return start;
  const cv::Ptr<cv::DownhillSolver> solver = cv::DownhillSolver::create(
      f, f->initialStep(),
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, evaluations, 1e-3));
  cv::Mat x = cv::Mat::zeros(1, f->getDims(), CV_64F);
  solver->minimize(x);
  return f->lawAt(x.ptr<double>()).value_or(start);
}

// Step 3b: `start`'s law (shape and scale) climbed to the frames' best field score (a law
// that does not grow out to the rim scores nothing). On a tangent-law camera 12 of 12
// frames posed at its B and A, none with B 2 % off at any A of a 5 % grid.
LawCandidate polish(const LawCandidate& start, const std::vector<FrameEdges>& edges,
                    const MirrorImage& mirror, const std::shared_ptr<const NearestLineGrid>& field,
                    const cv::Mat& mask, const BootstrapOptions& options) {
  const auto scored = [&](const RadialLaw& law) {
    LawCandidate c = start;
    c.law = law;
    c.field_score = 0;
    c.posed = 0;
    try {
      const CalibrationFit fit =
          law.toCalibration(mirror.center_px, mirror.rim_radius_px - 3, options.degree);
      return fieldScore(c, fit, edges, field, mask, options.localizer);
    } catch (const InputError&) {
      return c;
    }
  };
  const LawCandidate polished = scored(
      climb(start.law, options.polish_evaluations, options.min_height_m, options.max_height_m,
            [&](const RadialLaw& law) { return scored(law).field_score; }));
  return polished.field_score > start.field_score ? polished : start;
}

// The search annulus from the body out to the rim, and-ed with the mask file if given.
cv::Mat bootstrapMask(cv::Size size, const MirrorImage& mirror, const BootstrapOptions& options) {
  const double rim = mirror.rim_radius_px;
  cv::Mat mask = annulusMask(size, mirror.center_px, options.inner_share * rim, rim - 3);
  if (options.mask_path.empty()) return mask;
  return mask & readMaskPng(options.mask_path, size);
}

// Step 1's edges, chains and segments: calibration-free, once per frame.
std::vector<FrameEdges> frameEdges(const std::vector<cv::Mat>& frames, const cv::Mat& mask,
                                   const LocalizerOptions& options) {
  const EdgeDetector detector(options.canny, mask);
  std::vector<FrameEdges> edges;
  for (const cv::Mat& frame : frames) {
    const EdgeImage e = detector.detect(frame);
    edges.push_back(
        {frame, segmentChains(parseEdgeChains(e.edges, options.chains), options.segments)});
  }
  return edges;
}

// Step 2: every shape of every family, best aligned first.
std::vector<LawCandidate> rankShapes(const std::vector<FrameEdges>& edges,
                                     const MirrorImage& mirror, const BootstrapOptions& options,
                                     const std::function<void(const std::string&)>& say) {
  std::vector<LawCandidate> shapes;
  for (const RadialLawFamily family : options.families) {
    for (const RadialLaw& law : shapeGrid(family, mirror.rim_radius_px, options))
      shapes.push_back({law, alignment(law, edges, mirror.center_px), 0, 0, law});
    say(printed("%s law: shapes scored", radialLawFamilyName(family)));
  }
  std::stable_sort(shapes.begin(), shapes.end(), [](const LawCandidate& a, const LawCandidate& b) {
    return a.alignment > b.alignment;
  });
  return shapes;
}

// Step 3: the best shapes at every scale, on the field, best first.
std::vector<LawCandidate> rankScales(const std::vector<LawCandidate>& shapes,
                                     const std::vector<FrameEdges>& edges,
                                     const MirrorImage& mirror,
                                     const std::shared_ptr<const NearestLineGrid>& field,
                                     const cv::Mat& mask, const BootstrapOptions& options,
                                     const std::function<void(const std::string&)>& say) {
  std::vector<LawCandidate> scaled;
  const std::size_t tried =
      std::min(shapes.size(), static_cast<std::size_t>(options.scale_candidates));
  for (std::size_t k = 0; k < tried; ++k) {
    int scales = 0;
    for (int i = 0; i < options.scale_steps; ++i) {
      LawCandidate c = shapes[k];
      c.law.scale_m = geometric(options.min_scale_m, options.max_scale_m, i, options.scale_steps);
      if (scaleIsHeight(c.law.family) &&
          !(c.law.scale_m >= options.min_height_m && c.law.scale_m <= options.max_height_m))
        continue;
      ++scales;
      try {
        const CalibrationFit fit =
            c.law.toCalibration(mirror.center_px, mirror.rim_radius_px - 3, options.degree);
        scaled.push_back(fieldScore(c, fit, edges, field, mask, options.localizer));
      } catch (const InputError&) {
        continue;  // a law that does not grow out to the rim is no candidate
      }
    }
    say(printed("shape %zu of %zu (%s): tried at %d scales", k + 1, tried,
                shapes[k].law.describe().c_str(), scales));
  }
  std::stable_sort(scaled.begin(), scaled.end(), [](const LawCandidate& a, const LawCandidate& b) {
    return a.field_score > b.field_score;
  });
  return scaled;
}

// Every frame localized at `localizer`.
std::vector<BootstrapFrame> framesAt(const Localizer& localizer, const std::vector<cv::Mat>& frames,
                                     const std::vector<std::string>& names) {
  std::vector<BootstrapFrame> out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Localization r = localizer.localize(frames[i]);
    BootstrapFrame f;
    f.name = names[i];
    f.posed = r.estimate.ok;
    if (!f.posed) f.refused = poseFailureText(r.estimate.failure);
    f.pose = r.estimate.field_from_robot;
    f.confidence = r.estimate.confidence;
    out.push_back(f);
  }
  return out;
}

// Step 5: why the result may not be written ("": it may), the joint fit's verdict first.
std::string refusalOf(const RefineResult& refined, const std::vector<BootstrapFrame>& frames) {
  if (!refined.degenerate.empty()) return refined.degenerate;
  std::vector<Pose2> posed;
  for (const BootstrapFrame& f : frames)
    if (f.posed) posed.push_back(f.pose);
  const std::size_t distinct = distinctPoses(posed);
  if (distinct >= kMinDistinctPoses) return "";
  return printed(
      "the center: %zu frame(s) posed at %zu distinct pose(s) at the result; %zu or more "
      "distinct poses (%.2f m or %.0f deg apart) fix the mirror's center apart from the poses",
      posed.size(), distinct, kMinDistinctPoses, kDistinctPoseM, kDistinctPoseDeg);
}

// Steps 1-5 at options.degree (not kAutoDegree).
BootstrapResult bootstrapAtDegree(const std::vector<cv::Mat>& frames,
                                  const std::vector<std::string>& names, const FieldSpec& field,
                                  const BootstrapOptions& options,
                                  const BootstrapProgress& progress) {
  if (frames.size() != names.size())
    throw InputError(printed("bootstrap: %zu frames and %zu names", frames.size(), names.size()));
  if (frames.size() < kMinDistinctPoses)
    throw InputError(printed(
        "bootstrap: %zu frame(s); the mirror's center and every frame's pose need %zu frames or "
        "more, taken at distinct poses",
        frames.size(), kMinDistinctPoses));
  const std::function<void(const std::string&)> say = [&](const std::string& text) {
    if (progress) progress(text);
  };
  BootstrapResult result;
  result.mirror = findMirrorImage(frames, options.mirror);
  const Eigen::Vector2d center = result.mirror.center_px;
  const double rim = result.mirror.rim_radius_px;
  say(printed("mirror image: center (%.1f, %.1f) px, rim %.1f px", center.x(), center.y(), rim));

  const cv::Mat mask = bootstrapMask(frames.front().size(), result.mirror, options);
  const std::vector<FrameEdges> edges = frameEdges(frames, mask, options.localizer);
  // One grid for the hundreds of localizers steps 3 and 4 make, one per law they try.
  const auto grid = std::make_shared<const NearestLineGrid>(FieldModel(field));
  result.shapes = rankShapes(edges, result.mirror, options, say);
  result.scaled = rankScales(result.shapes, edges, result.mirror, grid, mask, options, say);
  if (result.scaled.empty() || result.scaled.front().field_score <= 0) {
    result.refusal = "no radial law tried gives any frame a pose on the field";
    return result;
  }
  // Step 3b: the best distinct shapes' best scales polished, the best of them chosen.
  for (const LawCandidate& c : result.scaled) {
    if (result.polished.size() >= static_cast<std::size_t>(options.polish_candidates)) break;
    if (std::any_of(result.polished.begin(), result.polished.end(), [&](const LawCandidate& p) {
          return p.start.shape == c.law.shape && p.start.scale_px == c.law.scale_px &&
                 p.start.family == c.law.family;
        }))
      continue;
    LawCandidate p = polish(c, edges, result.mirror, grid, mask, options);
    p.start = c.law;
    say(printed("polished: %s (score %.2f, %d posed) -> %s (score %.2f, %d posed)",
                c.law.describe().c_str(), c.field_score, c.posed, p.law.describe().c_str(),
                p.field_score, p.posed));
    result.polished.push_back(p);
  }
  result.chosen = *std::max_element(
      result.polished.begin(), result.polished.end(),
      [](const LawCandidate& a, const LawCandidate& b) { return a.field_score < b.field_score; });
  say("chosen: " + result.chosen.law.describe());

  // Step 4: the joint fit, held to the search annulus: inside it the body hides the floor,
  // and no edge there holds the polynomial.
  RadialCalibration start =
      result.chosen.law.toCalibration(center, rim - 3, options.degree).calibration;
  start.setMinRadiusPx(options.inner_share * rim);
  start.setMaskPath(options.mask_path);
  start.setImageSize(Eigen::Vector2i(frames.front().cols, frames.front().rows));
  LocalizerSetup& setup = result.setup;
  setup.image_size = frames.front().size();
  setup.rim_px = rim;
  setup.body_radius_m = 0.0;  // the body lies inside the calibration's smallest radius
  setup.options = options.localizer;
  const RefineObserver observe = localizingObserver(
      [&](std::size_t i) { return frames[i]; }, field, setup,
      [&](std::size_t i, const Localization& r, const std::optional<RefineFrame>&) {
        const std::string seen =
            r.estimate.ok ? printed("pose, confidence %.2f", r.estimate.confidence)
                          : std::string("no pose (") + poseFailureText(r.estimate.failure) + ")";
        say("refine: " + names[i] + ": " + seen);
      });
  result.start = start;
  RefineOptions refine = options.refine;
  refine.refused_in_last_round = true;  // the result is judged below (refusalOf)
  result.refined = refineCalibration(start, *grid, names, observe, refine);
  result.frames = framesAt(makeLocalizer(result.refined->calibration, grid, setup), frames, names);
  result.refusal = refusalOf(*result.refined, result.frames);
  return result;
}

// Step 6's test of a higher degree: the mean over frames of its confidence minus the lower
// one's (a refused frame 0), and the standard error of that mean.
std::pair<double, double> degreeGain(const std::vector<BootstrapFrame>& lower,
                                     const std::vector<BootstrapFrame>& higher) {
  std::vector<double> d;
  for (std::size_t i = 0; i < lower.size() && i < higher.size(); ++i)
    d.push_back((higher[i].posed ? higher[i].confidence : 0.0) -
                (lower[i].posed ? lower[i].confidence : 0.0));
  if (d.size() < 2) return {d.empty() ? 0.0 : d.front(), 0.0};
  const double n = static_cast<double>(d.size());
  double mean = 0, squares = 0;
  for (const double v : d) mean += v / n;
  for (const double v : d) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / (n - 1) / n)};
}

}  // namespace

double meanConfidence(const std::vector<BootstrapFrame>& frames) {
  double sum = 0;
  for (const BootstrapFrame& f : frames) sum += f.posed ? f.confidence : 0.0;
  return frames.empty() ? 0.0 : sum / static_cast<double>(frames.size());
}

BootstrapResult bootstrapCalibration(const std::vector<cv::Mat>& frames,
                                     const std::vector<std::string>& names, const FieldSpec& field,
                                     const BootstrapOptions& options,
                                     const BootstrapProgress& progress) {
  options.check();
  if (options.degree != kAutoDegree)
    return bootstrapAtDegree(frames, names, field, options, progress);
  // Step 6: a whole bootstrap at each degree, from the lowest. A result not refused beats a
  // refused one; of two not refused, the higher degree is kept only where it gains
  // significantly (degreeGain).
  std::optional<BootstrapResult> kept;
  int kept_degree = 0;
  std::vector<DegreeTrial> trials;
  for (const int degree : kAutoDegrees) {
    BootstrapOptions at = options;
    at.degree = degree;
    const std::string prefix = printed("degree %d: ", degree);
    BootstrapResult r = bootstrapAtDegree(frames, names, field, at, [&](const std::string& s) {
      if (progress) progress(prefix + s);
    });
    DegreeTrial trial{degree, meanConfidence(r.frames), r.refusal};
    bool take = !kept;
    if (kept) {
      trial.against = kept_degree;
      std::tie(trial.gain, trial.gain_se) = degreeGain(kept->frames, r.frames);
      const bool was_refused = !kept->refusal.empty(), refused = !r.refusal.empty();
      take = was_refused != refused ? !refused
             : refused              ? trial.gain > 0
                                    : trial.gain > kDegreeGainSe * trial.gain_se;
    }
    if (progress)
      progress(prefix +
               printed("mean confidence of the frames %.4f%s%s", trial.mean_confidence,
                       trial.refusal.empty() ? "" : (", refused: " + trial.refusal).c_str(),
                       take ? ", kept" : ""));
    if (take) {
      kept = std::move(r);
      kept_degree = degree;
    }
    trials.push_back(trial);
  }
  kept->degrees = trials;
  return *kept;
}

}  // namespace omnipitch
