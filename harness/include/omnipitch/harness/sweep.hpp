#pragma once
// Mirror what-if studies: one scene evaluated over a grid of parameter values.
//
// A parameter is a dotted path and a range, PATH=FROM:TO:STEPS (STEPS values, evenly
// spaced, FROM and TO included). The world and the model are kept apart: the renderer
// sees the scene's mirror with the swept values, the localizer a calibration fitted to
// what it assumes the mirror is — the same mirror, unless an `assumed.` path makes the
// two differ. Paths:
//   mirror.KEY            a numeric key of the mirror spec (world and assumed)
//   assumed.mirror.KEY    the mirror the calibration is fitted to only
//   camera.KEY            a numeric key of the scene's `camera` (a mirror profile's or a
//                         calibration camera's: camera.profile.gain, camera.focal_px), for
//                         world and model alike; mirror.* and image.* need the `mirror` key
//   cameras.index         which of the definition's camera files (SweepDefinition::cameras,
//                         a study's "cameras") the scene is seen through: 0 .. count - 1
//   assumed.field.KEY     a numeric key of the field spec the localizer is given (the
//                         renderer keeps the scene's field)
//   assumed.field.scale   that field spec's markings this many times their size (a field
//                         spec that does not match the field: misfit studies)
//   image.width           the image scaled to this width: width, height, focal length and
//                         principal point together (the same optics, another sensor)
//   calib.degree          the calibration polynomial's degree
//   calib.max_distance_m  the floor distance the calibration covers
//   scene.A.B             a numeric field of the scene file (e.g. scene.sensor.noise_sigma)
//   localizer.A.B         a localizer option (see sweepPaths())
// An unknown path, or a value that makes an invalid mirror or scene, is an error before
// any point runs.

#include <nlohmann/json.hpp>

#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "omnipitch/harness/evaluation.hpp"

namespace omnipitch {

struct SweepParam {
  std::string path;
  double from = 0, to = 0;
  int steps = 1;
  std::vector<double> values() const;
};

/// "PATH=FROM:TO:STEPS"; throws InputError saying what is wrong.
SweepParam parseSweepParam(const std::string& text);

/// Every path a sweep knows, for --help and error messages (KEY and A.B as patterns).
std::vector<std::string> sweepPaths();

struct SweepDefinition {
  std::string scene_path;
  std::vector<SweepParam> params;    // one or two
  std::vector<std::string> cameras;  // the camera files cameras.index picks from
  int frames = 60;                   // per point, evenly spread over the trajectory
  EvalOptions eval;                  // the base for every point

  void check() const;
};

/// A study file (scenes/studies/*.json): {"scene": PATH, "params": ["PATH=FROM:TO:STEPS",
/// ...], "frames": N (default 60), "track": true or false (default)}, the scene's path
/// relative to the study file. With "track" every point runs `eval --track`: the first N
/// frames in order through the tracker, scored unfolded.
struct SweepStudy {
  std::string scene_path;
  std::vector<SweepParam> params;
  std::vector<std::string> cameras;  // "cameras", relative to the study file
  int frames = 60;
  bool track = false;
};
/// Throws SpecError naming the file and the field that is wrong.
SweepStudy readSweepStudy(const std::string& path);

/// A grid point: its index in the grid (the first parameter varies slowest) and values.
struct SweepPoint {
  int index = 0;
  std::vector<double> values;
};

std::vector<SweepPoint> sweepPoints(const SweepDefinition& sweep);

/// The scene and options one point runs with; throws SpecError or InputError
/// for an unknown path or an invalid value.
struct PointSetup {
  Scene scene;
  EvalOptions eval;
  MirrorSpec assumed;
  // The true scene as rendered (the scene file and the mirror, with the point's mirror.*,
  // image.* and scene.* values): points with the same key see the same frames, which
  // runSweep renders once (EvalOptions::reuse).
  std::string scene_key;
};
PointSetup setupPoint(const SweepDefinition& sweep, const SweepPoint& point);

/// What one point of a sweep measured. The figures are sweep.csv's columns
/// (sweepColumns()); NaN where there is none (e.g. no frame got a pose). The sweep's CSV,
/// Markdown, JSON and plot read these fields.
struct SweepPointResult {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  int index = 0;
  std::vector<double> values;  // one per parameter, in their order
  int frames = 0;
  double success_rate = kNone;
  double with_pose_rate = kNone;                             // frames with a pose, right or wrong
  double position_median_m = kNone, position_p95_m = kNone;  // folded, over frames with a pose
  double position_max_m = kNone;  // the worst pose returned: a misfit's wrong poses show here
  double heading_median_deg = kNone, heading_p95_deg = kNone;
  double visible_success_rate = kNone;           // frames with the circle at least 70 % in view
  double calibration_max_error_m = kNone;        // the calibration against the true mirror
  double calibration_reach_m = kNone;            // the floor distance the calibration covers
  double xi = kNone, horizon_radius_px = kNone;  // the swept mirror's
  double radial_cm_per_px_at_2m = kNone, radial_cm_per_px_at_4m = kNone,
         radial_cm_per_px_at_8m = kNone;
  double wall_s = kNone, render_ms = kNone, localize_ms = kNone;  // timing: differs run to run
  // Non-empty: the point failed with this error, and the figures are kNone.
  std::string error;
  // Kept whole in points.json for whoever wants more; no writer reads them.
  nlohmann::json summary;     // the point's summary.json (docs/evaluation.md)
  nlohmann::json resolution;  // `mirror info` of the swept mirror, calibration aside
};

/// A figure of SweepPointResult: its column name (sweep.csv, points.json), the field, the
/// decimals it is printed with.
struct SweepColumn {
  std::string name;
  std::variant<int SweepPointResult::*, double SweepPointResult::*> field;
  int decimals = 0;
};
/// The figures, in sweep.csv's order (after index and the parameters).
const std::vector<SweepColumn>& sweepColumns();

/// A point as points.json holds it (a failed point: index, values and error), and back;
/// fromJson throws SpecError naming `where` and the key that is missing or not a number.
nlohmann::json toJson(const SweepPointResult& point);
SweepPointResult sweepPointFromJson(const nlohmann::json& j, const std::string& where);

/// How a shard runs. With `out_dir`, its folder is written before the first point and again
/// after every point, so that it always holds a valid partial result (sweep.json, then
/// points.json with every point finished so far); the folder is held by a lock while the
/// shard runs.
struct SweepRunOptions {
  int shard = 0, shards = 1;  // the points with index % shards == shard (all: 0 of 1)
  std::string out_dir;        // empty: nothing written
  // Keep the points out_dir already holds from a run of the same sweep and shard (its
  // sweep.json must equal this run's, or it is an error naming the key), and run the rest;
  // points recorded as failed run again.
  bool resume = false;
  // Write into out_dir even when it holds another command's results (OutputFolder).
  bool force = false;
  std::function<void(const std::string&)> log;  // a line per point, progress, warnings
};

/// Runs a shard's points in index order and returns them, those kept by --resume included.
/// Every point is set up (and so checked) before the first runs. A point whose evaluation
/// throws InputError (bad data at that point: a mask of another size, a mirror that sees
/// too little) is recorded with its error (SweepPointResult::error) and the sweep goes on;
/// any other exception is a bug and leaves runSweep, the points before it written.
std::vector<SweepPointResult> runSweep(const SweepDefinition& sweep,
                                       const SweepRunOptions& options);
/// The same without a folder.
std::vector<SweepPointResult> runSweep(const SweepDefinition& sweep, int shard, int shards,
                                       const std::function<void(const std::string&)>& log);

/// The sweep's description, written beside its points so that shards can be merged: the
/// grid, frames, seed, the shard, and under "inputs" everything else that changes a result
/// (the canonical paths and digests of the scene and of the field, mirror, assets and mask
/// it uses, the Canny backend and thresholds, the localizer and calibration options, the
/// program's version). Throws SpecError for a scene that cannot be read.
nlohmann::json sweepJson(const SweepDefinition& sweep, int shard = 0, int shards = 1);

/// Writes DIR/points.json (every point, failed ones with their error), sweep.csv, sweep.md
/// and sweep.png (the points that ran; sweep.md also lists failed points and those not run
/// yet), then DIR/sweep.json.
void writeSweep(const nlohmann::json& definition, std::vector<SweepPointResult> points,
                const std::string& dir);

/// What a merge found: the sweep's points, and of them the failed and the missing ones.
struct SweepMergeSummary {
  int points = 0, failed = 0, missing = 0;
};

/// Reads shard folders written by runSweep, checks they belong to one sweep (their
/// sweep.json equal but for the shard; the error names the first key that differs and
/// both values) and hold each point at most once, and writes the merged outputs into
/// `out_dir`. A point that failed or that no folder holds is an error that lists them,
/// unless `allow_partial`: then what there is is merged.
SweepMergeSummary mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                              bool allow_partial = false);

/// sweep.csv's columns that are timing (they differ from run to run).
const std::vector<std::string>& sweepTimingColumns();

}  // namespace omnipitch
