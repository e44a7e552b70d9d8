#pragma once
// A calibration from field frames alone (`omnipitch calib bootstrap`): frames taken on a
// known field at several poses, no calibration, no mirror spec, as a team with a new robot
// has them.
//
//   1. The mirror's image: its center and rim from the frames (mirror_image.hpp).
//   2. The radial law's shape: for each law of radial_law.hpp over a grid of its horizon
//      and shape, how well every frame's straight image segments (the localizer's), mapped
//      to the floor, line up with two perpendicular directions (the field's axes): at the
//      right law a line's segments agree to a degree, a wrong one bends every line. The
//      scale A turns no segment, so it is held at 1 m. (Straightness alone, the edge
//      chains' pieces' distance from a line, did not tell the laws apart: on rendered
//      frames a 60-pixel piece of a line bends less under a wrong law than the chain's
//      own pixel steps, 0.42 px RMS at the right law and the wrong ones alike.)
//   3. The scale: the best shapes, each at scales A on a geometric grid (A the viewpoint's
//      height within min_height_m .. max_height_m where the law's A is one), each frame
//      localized on the field at the law's polynomial (radial_law.hpp's toCalibration);
//      the score is the sum over frames of the chosen pose's share of inliers (the model
//      fit's confidence), which only the right size of field gives.
//      3b. The best few moved continuously (the downhill simplex over B, A and the shape)
//      to the highest score: the grid is coarse and the score peaks narrowly.
//   4. The joint fit: calib refine (refine.hpp) from the best law, with every frame's pose
//      unknown, in rounds.
//   5. Degeneracy: what the joint fit calls degenerate (RefineResult::degenerate: too few
//      distinct poses, lines of one direction, too few edges far out), or frames accepted
//      at the result at fewer than kMinDistinctPoses distinct poses, is said in
//      BootstrapResult::refusal, and `calib bootstrap` then writes nothing. With
//      options.refine.jackknife, the refit without each pose says how far the center and
//      the floor distances may be off.
//   6. The polynomial's degree (degree kAutoDegree): steps 2-5 at each of kAutoDegrees, from
//      the lowest. A higher degree is kept only where its frames' confidence (the pose's
//      share of inliers, a refused frame 0) rises over the degree kept so far by more than
//      kDegreeGainSe standard errors of the frames' paired differences: on its own frames a
//      higher degree scores a little higher by chance, its coefficients closer to their
//      edges. A result not refused beats a refused one. Each degree's polynomial
//      approximates the laws a little differently, so the law chosen may differ too: on the
//      tangent camera degree 10 chose the tangent law and 12 an equiangular one.

#include <opencv2/core.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/calib/mirror_image.hpp"
#include "omnipitch/calib/radial_law.hpp"
#include "omnipitch/calib/refine.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"

namespace omnipitch {

/// BootstrapOptions::degree: chosen by the frames among kAutoDegrees (step 6).
constexpr int kAutoDegree = 0;
/// The degrees step 6 tries.
constexpr int kAutoDegrees[] = {8, 10, 12};
/// Step 6's bar, in standard errors of the mean paired gain (a one-sided test at about 2 %).
/// Measured on 12 rendered frames each (gain over degree 8, standard errors; the floor error
/// within 1-5 m at 8 / 10 / 12): the equiangular mirror 10 by 5.2, 12 by 3.3 below 10 (4.9 /
/// 1.4 / 2.9 cm); the tangent camera 10 by 1.7, 12 by 2.8 (4.4 / 1.9 / 1.4 cm); the default
/// mirror 10 by 0.3, 12 by 1.7 (0.2 / 0.2 / 0.3 cm); the narrow lens 10 by 1.4, 12 by 1.4
/// (0.9 / 0.2 / 0.4 cm); the kept degree is each one's whose goals the tests meet (10, 12, 8,
/// 8). With the highest mean alone, the narrow lens took 12 and its new frames' median came
/// out 0.9 cm worse than the true calibration's (the goal: 0.5).
constexpr double kDegreeGainSe = 2.0;

struct BootstrapOptions {
  BootstrapOptions() { refine.rounds = 3; }

  std::vector<RadialLawFamily> families = allRadialLawFamilies();
  int horizon_steps = 12;  // the horizon from min_horizon to max_horizon x the rim
  double min_horizon = 0.9, max_horizon = 4.0;
  int shape_steps = 10;      // each family's shape over its range
  int scale_candidates = 3;  // the best aligned shapes tried at every scale
  int scale_steps = 28;      // A from min_scale_m to max_scale_m
  double min_scale_m = 0.15, max_scale_m = 3.0;
  // A law whose A is the viewpoint's height (scaleIsHeight) is tried and polished only
  // within these heights: an MSL robot is at most 0.8 m tall, its mirror on top. Without
  // them, laws 2.4-2.7 times too large won the field score on the equiangular and the
  // tangent cameras, and with the upper bound alone one 3 times too small (the MSL field's
  // penalty area is about three times its goal area: a field seen that much smaller or
  // larger lays one over the other).
  double min_height_m = 0.35, max_height_m = 1.2;
  int polish_candidates = 3;    // the best scored distinct shapes polished (step 3b)
  int polish_evaluations = 80;  // field scores each polish may take at most; 0: none
  double inner_share = 0.25;    // the search annulus starts at this share of the rim
  int degree = kAutoDegree;     // of the calibration's polynomial, 2 .. 12, or chosen
  // A mask PNG of the frames' size (0 at the static pixels to ignore: the body, the struts;
  // `calib mask` makes one); "": none. The calibration written carries it.
  std::string mask_path;
  LocalizerOptions localizer;
  // The joint fit's, in 3 rounds instead of refine's 2 (set by the constructor): the
  // bootstrap's start is farther off than a calibration's. On the lab's four frames a third
  // round took the poses from 0.3-5.5 cm of the carpet calibration's to 1.0-3.4 cm, the
  // center from 1.4 to 0.7 px.
  RefineOptions refine;
  MirrorImageOptions mirror;

  /// Throws InputError naming the option and the value.
  void check() const;
};

/// A law tried: its alignment (step 2) and, if tried at scale, its field score (step 3).
struct LawCandidate {
  RadialLaw law;
  double alignment = 0;    // the frames' mean share of segment length along their axes
  double field_score = 0;  // sum of the frames' confidences
  int posed = 0;           // frames given a pose the localizer accepts
  RadialLaw start;         // a polished law's (step 3b): the grid's law it started from
};

struct BootstrapFrame {
  std::string name;
  bool posed = false;   // an accepted pose at the bootstrapped calibration
  std::string refused;  // why not ("" when posed)
  Pose2 pose;
  double confidence = 0;
};

/// Step 6: a degree tried and how its result did.
struct DegreeTrial {
  int degree = 0;
  double mean_confidence = 0;  // over every frame, a refused one 0
  std::string refusal;         // its result's ("": it could be written)
  int against = 0;             // the degree kept before it (0: the first tried)
  double gain = 0;             // the mean of its frames' confidence minus against's
  double gain_se = 0;          // that mean's standard error
};

struct BootstrapResult {
  MirrorImage mirror;
  std::vector<LawCandidate> shapes;        // every shape tried, best aligned first
  std::vector<LawCandidate> scaled;        // every (shape, scale) tried, best first
  std::vector<LawCandidate> polished;      // step 3b's, in the order of their starts
  LawCandidate chosen;                     // the best polished
  std::optional<RadialCalibration> start;  // the chosen law's polynomial, the fit's start
  std::optional<RefineResult> refined;     // none when refused before the fit
  std::vector<BootstrapFrame> frames;      // at the refined calibration
  // How the fit and `frames` localized: makeLocalizer(calibration, field, setup).
  LocalizerSetup setup;
  std::string refusal;               // "" when the calibration may be written; else why not
  std::vector<DegreeTrial> degrees;  // step 6's (degree kAutoDegree), in the order tried
};

/// The mean confidence of `frames` (step 6's score): a refused frame counts 0.
double meanConfidence(const std::vector<BootstrapFrame>& frames);

/// Hears the steps' progress ("shape 3 of 4 laws", ...).
using BootstrapProgress = std::function<void(const std::string&)>;

/// Bootstraps a calibration from `frames` (8-bit, one size, grey or BGR; `names` one per
/// frame) on `field`. Throws InputError for bad options, fewer than kMinDistinctPoses frames, names
/// and frames of different counts, and frames findMirrorImage refuses; a set that does
/// not fix the calibration is not thrown but said in `refusal`.
BootstrapResult bootstrapCalibration(const std::vector<cv::Mat>& frames,
                                     const std::vector<std::string>& names, const FieldSpec& field,
                                     const BootstrapOptions& options = {},
                                     const BootstrapProgress& progress = {});

}  // namespace omnipitch
