#pragma once
// End-to-end evaluation of one scene: render every frame, localize it, score it against
// the renderer's ground truth.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/calib/center_check.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/scoring/scoring.hpp"
#include "omnipitch/sim/gl_context.hpp"
#include "omnipitch/sim/scene.hpp"
#include "omnipitch/tracker/tracker.hpp"

namespace omnipitch {

/// The frames one evaluateScene rendered, kept for the next over the same true scene. The
/// renderer is deterministic (the same scene, seed and frame give the same bytes), so a
/// sweep's points that differ only in what the localizer is told or how it is set
/// (assumed.*, calib.*, localizer.*) render their frames once.
struct RenderedFrames {
  std::string key;          // the true scene the frames are of, as the caller names it
  std::vector<int> frames;  // trajectory indices, in the records' order
  std::vector<cv::Mat> images;
  std::vector<double> render_ms;       // each frame's render time when it was rendered
  std::vector<double> circle_visible;  // FrameRecord::circle_visible
  std::string gl;                      // what rendered them
};

struct EvalOptions {
  int frames = 0;                     // 0: every frame; else this many, evenly spread
  std::optional<std::uint64_t> seed;  // replaces the scene's (sensor noise, carpet)
  LocalizerOptions localizer;         // the Canny backend, model_fit = false for the paper alone
  std::string mask_path;              // a search mask PNG and-ed in (struts); empty: none
  std::optional<GlBackend> gl;        // the renderer's OpenGL backend; none: GlContext's default
  std::string calib_path;             // a calibration file; empty: fitted to a mirror, that is
  std::optional<MirrorSpec> assumed_mirror;      // this one (the localizer's belief), or the
                                                 // scene's when none
  std::optional<FieldSpec> assumed_field;        // the field the localizer is given; the scene's
                                                 // when none (a wrong one: misfit studies)
  int calib_degree = kDefaultCalibrationDegree;  // the fitted calibration's degree
  // Frames mode: check the calibration against the frames' line edges (checkCenter of
  // calib/center_check.hpp, on up to kCenterCheckMaxFrames of them evenly spread):
  // EvalResult::center_check. `eval` does; a sweep's points do not.
  bool check_center = false;
  double calib_max_distance_m = kDefaultCalibrationDistanceM;  // and the floor distance it covers
  int threads = 1;  // localizer threads beside the renderer; 0: all on one thread
  // Track mode: the first `frames` consecutive frames (0: all) in order through the tracker,
  // with the scene's odometry and heading sensor, scored unfolded (see TrackSummary).
  bool track = false;
  StartHalf start_half = StartHalf::kOwn;
  TrackerOptions tracker;  // track mode's (a sweep's tracker.NAME paths set them)
  // Whether tracker.exposure_frames was given (a sweep's path), 0 included; if not, the
  // tracker takes the scene's shutter, as a team knows its own camera (trackingOptions).
  bool tracker_exposure_given = false;
  SuccessThresholds right;
  // Called after each frame from the rendering thread: frames done, of total, seconds so far.
  std::function<void(int, int, double)> progress;
  // With `reuse` set: the frames it holds under `scene_key`, when they are this run's
  // frames, are used instead of rendered; otherwise this run's frames are left there under
  // `scene_key` once it succeeds. The caller answers for the key: equal keys must mean
  // the same true scene (Scene, seed, GL backend), whatever the localizer assumes.
  RenderedFrames* reuse = nullptr;
  std::string scene_key;

  void check() const;
};

struct FrameRecord {
  int frame = 0;  // index into the scene's trajectory
  Pose2 truth;
  double circle_visible = 0;  // share of the center circle's centerline in view
  bool ok = false;
  PoseFailure failure = PoseFailure::kNone;  // why no pose
  Pose2 estimate, twin;
  double confidence = 0;
  // The model fit at the pose, refused or not (0 without one): the share of the segment
  // points on the field near a line, the points of lines on the run-off that the model
  // lacks (linesBeyondField), and the share of the model's lines in clear view that the
  // frame's segments support.
  double fit_inlier_fraction = 0, line_support = 0;
  int lines_beyond = 0;
  int near_lines = 0;  // segments near the robot admitted at the pose (admitNearLines)
  FrameScore score;
  Eigen::Vector2d true_center_m{0, 0};                  // the center spot in the robot frame
  Eigen::Vector2d estimated_center_m{0, 0};             // where the estimate puts it (when ok)
  double render_ms = 0, canny_ms = 0, localize_ms = 0;  // localize: the stages after Canny
  // Track mode.
  std::optional<TrackStatus> status;
  double half_probability = 0;  // that the pose, not its twin, is the robot's
  bool half_known = true;       // the tracker's half is not a guess (TrackResult::half_known)
  // The tracker's calibration of the odometry (TrackResult::odometry_scale, ...).
  Eigen::Vector2d odometry_scale{1.0, 1.0};
  double odometry_drift_rad_per_m = 0;
  bool slipping = false;
};

/// A kidnap of the scene and when the track was right again: the first frame from which
/// every frame up to the next kidnap (or the end) has a pose within the success thresholds,
/// unfolded; -1 if none.
struct KidnapRecovery {
  int frame = 0;
  bool mirrored = false;
  int frames_to_recovery = -1;
};

/// Track mode's own figures (the errors are the summary's, unfolded in track mode; the
/// share on the right half of all frames is EvalResult::right_half_share, the tracker's
/// time EvalResult::localize_ms).
struct TrackSummary {
  double right_half_share_after_1s = 0;  // of the frames after the first second: a pose on
                                         // the robot's half, the half known
  int frames_lost = 0;                   // with the status lost
  int frames_slipping = 0;               // a slip's frames (TrackResult::slipping)
  // The odometry's calibration at the last frame with a pose (frames.csv: every frame's).
  Eigen::Vector2d odometry_scale{1.0, 1.0};
  double odometry_drift_rad_per_m = 0;
  int relocalizations = 0;  // frames with the status relocalized
  std::vector<KidnapRecovery> kidnaps;
};

/// Frames whose circle visibility lies in [min, max) (the last bin includes 1).
struct VisibilityBin {
  double min = 0, max = 0;
  ScoreSummary summary;
};

/// Frames whose true pose lies [min_m, max_m) from the center spot (the last bin: on).
struct DistanceBin {
  double min_m = 0, max_m = 0;
  ScoreSummary summary;
};

struct EvalResult {
  std::string mode = "frames";  // "frames", "track" (eval --track) or "score" (omnipitch score)
  bool unfolded = false;        // errors of the pose itself, not folded over the symmetry
  bool track = false;           // track mode: records in frame order, unfolded
  TrackSummary track_summary;
  double right_half_share = 0;  // frames with a pose on the robot's half, of all
  // Of all frames (unfolded): a pose whose half the tracker says it does not know (`track`'s
  // half column, FrameRecord::half_known), counted neither right nor wrong; and a pose on
  // the wrong half, the half claimed known.
  double half_unknown_share = 0, wrong_half_share = 0;
  std::string scene_path;
  std::string scene_name;     // the file's stem
  std::string canny_backend;  // "cpu" or "opencl"
  std::string canny_device;   // what ran Canny, as the localizer reports it
  std::string opencl_device;  // the OpenCL device, empty when none
  std::string gl;             // what rendered: OmniRenderer::glDescription()
  std::uint64_t seed = 0;
  SuccessThresholds right;
  std::vector<FrameRecord> records;
  ScoreSummary summary;  // folded; in track mode unfolded (success on the absolute errors)
  ScoreSummary visible;  // frames with at least kVisibleCircle of the circle in view
  std::vector<VisibilityBin> by_visibility;
  std::vector<DistanceBin> by_distance;
  double render_ms = 0, canny_ms = 0, localize_ms = 0;  // medians
  double wall_s = 0;                                    // the whole run
  int frames_rendered = 0;  // 0 when the frames came from EvalOptions::reuse
  // The calibration against the scene's true mirror: the largest floor distance error
  // over the pixels that see the floor up to the calibration's reach.
  double calib_max_error_m = 0;
  // With EvalOptions::check_center and 10 frames or more with a pose hypothesis.
  std::optional<CenterCheck> center_check;
};

/// The visibility above which the paper's method is expected to work (the end-to-end
/// test's 70 %).
constexpr double kVisibleCircle = 0.7;
/// Edges of the visibility bins.
inline const std::vector<double> kVisibilityEdges = {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0};
/// Edges of the distance bins (the robot's distance from the center spot, metres): how the
/// error grows as the center circle and the far lines recede.
inline const std::vector<double> kDistanceEdgesM = {0.0, 2.0, 4.0, 6.0, 8.0, 12.0};

/// The calibration the harness localizes `scene` with: options.calib_path's, else one
/// fitted to the mirror the localizer assumes (options.assumed_mirror, else the scene's)
/// with options.calib_degree out to options.calib_max_distance_m.
RadialCalibration sceneCalibration(const Scene& scene, const EvalOptions& options = {});
/// The localizer of the scene's frames through `calibration`: on the field it assumes
/// (options.assumed_field, else the scene's), searching inside the true mirror's rim,
/// through options.mask_path, with options.localizer (makeLocalizer).
Localizer sceneLocalizer(const Scene& scene, const RadialCalibration& calibration,
                         const EvalOptions& options = {});

/// Track mode's tracker options for `scene`: options.tracker, its exposure_frames the
/// scene's shutter (exposure time times frame rate, at most 1) unless
/// options.tracker_exposure_given.
TrackerOptions trackingOptions(const Scene& scene, const EvalOptions& options);

/// Throws SpecError (scene, calibration) or InputError (rendering).
EvalResult evaluateScene(const std::string& scene_path, const EvalOptions& options);
EvalResult evaluateScene(const Scene& scene, const EvalOptions& options);

/// The errors a frame is scored by: folded over the center symmetry, or the pose's own.
inline const PoseErrors& countedErrors(const FrameRecord& f, bool unfolded) {
  return unfolded ? f.score.absolute : f.score.folded;
}

/// Fills summary, visible, by_visibility, by_distance and right_half_share from the records' scores
/// (folded, or unfolded when `unfolded`).
void summarizeRecords(EvalResult* result);

/// The summary.json contract (docs/evaluation.md).
nlohmann::json summaryJson(const EvalResult& result);
/// frames.csv: one row per frame.
std::string framesCsv(const EvalResult& result);

}  // namespace omnipitch
