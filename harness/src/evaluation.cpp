#include "omnipitch/harness/evaluation.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/mirror/calibration_camera.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/sim/motion_sensors.hpp"
#include "omnipitch/sim/omni_renderer.hpp"

namespace omnipitch {
namespace {

using Clock = std::chrono::steady_clock;

// Frames rendered and waiting for a localizer thread, at most `capacity` at once.
class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity) : capacity_(capacity) {}

  void push(std::size_t k, cv::Mat image) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return queue_.size() < capacity_ || closed_; });
    if (closed_) return;
    queue_.emplace_back(k, std::move(image));
    not_empty_.notify_one();
  }
  // False when closed and drained.
  bool pop(std::size_t* k, cv::Mat* image) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return !queue_.empty() || closed_; });
    if (queue_.empty()) return false;
    *k = queue_.front().first;
    *image = std::move(queue_.front().second);
    queue_.pop_front();
    not_full_.notify_one();
    return true;
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::deque<std::pair<std::size_t, cv::Mat>> queue_;
  bool closed_ = false;
  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
};

// `kept`, if given: the frame's line edges and pose as the center check fits them.
void localizeInto(const Localizer& localizer, const cv::Mat& image, FrameRecord* r,
                  std::string* device, std::optional<RefineFrame>* kept = nullptr) {
  const Localization l = localizer.localize(image);
  if (kept != nullptr) *kept = centerCheckFrame(l);
  *device = l.device;
  r->canny_ms = l.ms.canny;
  r->localize_ms = l.ms.afterCanny();
  r->ok = l.estimate.ok;
  r->failure = l.estimate.failure;
  r->confidence = l.estimate.confidence;
  r->fit_inlier_fraction = l.fit.on_field_inlier_fraction;
  r->lines_beyond = l.beyond.points;
  r->line_support = l.support.share;
  r->near_lines = l.near_lines;
  if (r->ok) {
    r->estimate = l.estimate.field_from_robot;
    r->twin = l.estimate.twin;
    r->estimated_center_m = r->estimate.inverse() * Eigen::Vector2d::Zero();
  }
  r->score = scoreFrame(r->truth, r->ok ? std::optional<Pose2>(r->estimate) : std::nullopt);
}

void trackInto(Tracker& tracker, const cv::Mat& image, const std::optional<Pose2>& odometry,
               const std::optional<HeadingReading>& heading, FrameRecord* r, std::string* device) {
  const TrackResult t = tracker.track(image, odometry, heading);
  *device = t.observation.device;
  r->canny_ms = t.observation.ms.canny;
  r->localize_ms = t.observation.ms.afterCanny() + t.track_ms;
  r->ok = t.ok;
  r->failure = t.ok ? PoseFailure::kNone : t.observation.estimate.failure;
  r->confidence = t.fit.on_field_inlier_fraction;
  r->status = t.status;
  if (r->ok) {
    r->estimate = t.field_from_robot;
    r->twin = t.field_from_robot.centerTwin();
    r->estimated_center_m = r->estimate.inverse() * Eigen::Vector2d::Zero();
    r->half_probability = t.hypotheses.front().probability;
    r->half_known = t.half_known;
    r->odometry_scale = t.odometry_scale;
    r->odometry_drift_rad_per_m = t.odometry_drift_rad_per_m;
    r->slipping = t.slipping;
  }
  r->score = scoreFrame(r->truth, r->ok ? std::optional<Pose2>(r->estimate) : std::nullopt);
}

// The score a summary counts: folded, or in track mode the estimate's own (unfolded).
FrameScore counted(const FrameRecord& r, bool unfolded) {
  FrameScore s = r.score;
  s.folded = countedErrors(r, unfolded);
  return s;
}

ScoreSummary summarizeWhere(const std::vector<FrameRecord>& records, const SuccessThresholds& right,
                            bool unfolded, const std::function<bool(const FrameRecord&)>& keep) {
  std::vector<FrameScore> scores;
  for (const FrameRecord& r : records) {
    if (keep(r)) scores.push_back(counted(r, unfolded));
  }
  return summarize(scores, right);
}

TrackSummary trackSummary(const EvalResult& result, const Scene& scene) {
  TrackSummary t;
  const int first_second = static_cast<int>(std::lround(scene.fps));
  int right_late = 0, late = 0;
  for (const FrameRecord& r : result.records) {
    const bool on_half = r.ok && r.half_known && !r.score.twin_nearer;
    if (r.frame >= first_second) {
      ++late;
      right_late += on_half ? 1 : 0;
    }
    t.frames_lost += r.status == TrackStatus::kLost ? 1 : 0;
    t.frames_slipping += r.slipping ? 1 : 0;
    if (r.ok) {
      t.odometry_scale = r.odometry_scale;
      t.odometry_drift_rad_per_m = r.odometry_drift_rad_per_m;
    }
    t.relocalizations += r.status == TrackStatus::kRelocalized ? 1 : 0;
  }
  const int n = static_cast<int>(result.records.size());
  t.right_half_share_after_1s = late ? static_cast<double>(right_late) / late : 0.0;

  std::vector<KidnapEvent> kidnaps = scene.kidnaps;
  std::sort(kidnaps.begin(), kidnaps.end(),
            [](const KidnapEvent& a, const KidnapEvent& b) { return a.frame < b.frame; });
  for (std::size_t i = 0; i < kidnaps.size(); ++i) {
    const int from = kidnaps[i].frame;
    if (from >= n) break;
    const int to = i + 1 < kidnaps.size() ? std::min(n, kidnaps[i + 1].frame) : n;
    KidnapRecovery k{from, !kidnaps[i].to.has_value(), -1};
    // The first frame from which every frame up to `to` is right, unfolded.
    for (int j = to - 1; j >= from; --j) {
      if (!isSuccess(counted(result.records[static_cast<std::size_t>(j)], true), result.right))
        break;
      k.frames_to_recovery = j - from;
    }
    t.kidnaps.push_back(k);
  }
  return t;
}

// The frames of one evaluation: rendered here, or, where the last evaluation rendered the
// same frames of the same true scene (EvalOptions::reuse), its images again; what is
// rendered here is kept for the next one when options.reuse asks for it.
class EvalFrames {
 public:
  EvalFrames(const Scene& scene, const EvalOptions& options,
             const std::vector<FrameRecord>& records)
      : options_(options) {
    std::vector<int> frames;
    for (const FrameRecord& r : records) frames.push_back(r.frame);
    if (options.reuse && options.reuse->key == options.scene_key &&
        options.reuse->frames == frames) {
      held_ = options.reuse;
      gl_ = held_->gl;
      return;
    }
    renderer_.emplace(scene, options.gl);
    gl_ = renderer_->glDescription();
    if (options.reuse) fresh_ = {options.scene_key, frames, {}, {}, {}, gl_};
  }

  const std::string& gl() const { return gl_; }

  // Frame k, its render time and circle visibility into `r`; counts what it renders.
  cv::Mat frame(std::size_t k, FrameRecord* r, int* rendered) {
    if (held_) {
      r->render_ms = held_->render_ms[k];
      r->circle_visible = held_->circle_visible[k];
      return held_->images[k];
    }
    const auto t0 = Clock::now();
    RenderedFrame f = renderer_->render(r->truth, r->frame);
    r->render_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    r->circle_visible = f.circle_visible;
    ++*rendered;
    if (options_.reuse) {
      fresh_.images.push_back(f.image);
      fresh_.render_ms.push_back(r->render_ms);
      fresh_.circle_visible.push_back(r->circle_visible);
    }
    return std::move(f.image);
  }

  // The frames rendered here, for the next evaluation (when asked for and not reused).
  void handBack() {
    if (options_.reuse && !held_) *options_.reuse = std::move(fresh_);
  }

 private:
  const EvalOptions& options_;
  const RenderedFrames* held_ = nullptr;
  std::optional<OmniRenderer> renderer_;
  RenderedFrames fresh_;
  std::string gl_;
};

// The frames to evaluate: all, or `options.frames` of them, evenly spread (in track mode,
// the first ones, in order), each with its truth.
std::vector<FrameRecord> selectedFrames(const Scene& scene, const EvalOptions& options) {
  const std::size_t total = scene.trajectory.size();
  const std::size_t n =
      options.frames > 0 ? std::min(total, static_cast<std::size_t>(options.frames)) : total;
  std::vector<FrameRecord> records(n);
  for (std::size_t k = 0; k < n; ++k) {
    FrameRecord& r = records[k];
    r.frame = static_cast<int>(options.track ? k : k * total / n);
    r.truth = scene.trajectory[static_cast<std::size_t>(r.frame)];
    r.true_center_m = r.truth.inverse() * Eigen::Vector2d::Zero();
  }
  return records;
}

// Frames 0 .. n-1 rendered in order on this thread and processed on `threads` others (0:
// everything on this one), `report` after each is rendered. The first exception on any
// thread stops the others and is rethrown here.
void renderAndProcess(std::size_t n, int threads, const std::function<cv::Mat(std::size_t)>& render,
                      const std::function<void(std::size_t, const cv::Mat&)>& process,
                      const std::function<void(std::size_t)>& report) {
  if (threads == 0) {
    for (std::size_t k = 0; k < n; ++k) {
      process(k, render(k));
      report(k + 1);
    }
    return;
  }
  FrameQueue queue(2 * static_cast<std::size_t>(threads));
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&] {
      std::size_t k;
      cv::Mat image;
      while (queue.pop(&k, &image)) {
        try {
          process(k, image);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          queue.close();
        }
      }
    });
  }
  try {
    for (std::size_t k = 0; k < n; ++k) {
      queue.push(k, render(k));
      report(k + 1);
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
  }
  queue.close();
  for (std::thread& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
}

// The medians of the frames' times.
void summarizeTimes(EvalResult* result) {
  std::vector<double> render, canny, localize;
  for (const FrameRecord& r : result->records) {
    render.push_back(r.render_ms);
    canny.push_back(r.canny_ms);
    localize.push_back(r.localize_ms);
  }
  result->render_ms = medianOrZero(render);
  result->canny_ms = medianOrZero(canny);
  result->localize_ms = medianOrZero(localize);
}

}  // namespace

void summarizeRecords(EvalResult* result) {
  EvalResult& r = *result;
  r.summary =
      summarizeWhere(r.records, r.right, r.unfolded, [](const FrameRecord&) { return true; });
  r.visible = summarizeWhere(r.records, r.right, r.unfolded, [](const FrameRecord& f) {
    return f.circle_visible >= kVisibleCircle;
  });
  // Bins [edge k, edge k+1) of a frame's value, the last one closed (visibility) or open
  // (distance) at its top.
  const auto bins = [&](const std::vector<double>& edges, auto value, auto* out) {
    out->clear();
    for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
      const double lo = edges[b], hi = edges[b + 1];
      const bool last = b + 2 == edges.size();
      out->push_back(
          {lo, hi, summarizeWhere(r.records, r.right, r.unfolded, [&](const FrameRecord& f) {
             const double v = value(f);
             return v >= lo && (v < hi || last);
           })});
    }
  };
  bins(
      kVisibilityEdges, [](const FrameRecord& f) { return f.circle_visible; }, &r.by_visibility);
  bins(
      kDistanceEdgesM, [](const FrameRecord& f) { return f.truth.t.norm(); }, &r.by_distance);
  // A pose whose half the tracker does not know is neither right nor wrong.
  int right = 0, wrong = 0, unknown = 0;
  for (const FrameRecord& f : r.records) {
    if (!f.ok) continue;
    (!f.half_known ? unknown : f.score.twin_nearer ? wrong : right) += 1;
  }
  const double n = std::max<std::size_t>(r.records.size(), 1);
  r.right_half_share = right / n;
  r.wrong_half_share = wrong / n;
  r.half_unknown_share = unknown / n;
}

void EvalOptions::check() const {
  if (frames < 0) throw InputError("frames must be >= 0 (0: every frame)");
  if (threads < 0 || threads > 64) throw InputError("threads must be 0 .. 64");
  if (!(right.position_m > 0) || !(right.heading_deg > 0))
    throw InputError("success thresholds must be > 0");
}

EvalResult evaluateScene(const std::string& scene_path, const EvalOptions& options) {
  return evaluateScene(loadScene(scene_path), options);
}

RadialCalibration sceneCalibration(const Scene& scene, const EvalOptions& options) {
  if (!options.calib_path.empty()) return RadialCalibration::load(options.calib_path);
  if (!scene.camera || options.assumed_mirror) {
    return calibrateCamera(OmniCamera(options.assumed_mirror.value_or(scene.mirror)),
                           options.calib_degree, options.calib_max_distance_m)
        .calibration;
  }
  // A calibration camera is its own calibration; any other camera gets the paper's
  // polynomial fitted as far as it sees the floor all around (less 2 %, off the rim).
  const std::shared_ptr<const CameraModel> camera = sceneCamera(scene);
  if (const auto* c = dynamic_cast<const CalibrationCamera*>(camera.get())) return c->calibration();
  return calibrateCamera(*camera, options.calib_degree,
                         std::min(options.calib_max_distance_m, 0.98 * camera->floorRangeM()))
      .calibration;
}

Localizer sceneLocalizer(const Scene& scene, const RadialCalibration& calibration,
                         const EvalOptions& options) {
  LocalizerSetup setup;
  const std::shared_ptr<const CameraModel> camera = sceneCamera(scene);
  setup.image_size = {camera->width(), camera->height()};
  setup.rim_px = camera->rimRadiusPx();
  setup.mask_path = options.mask_path;
  setup.options = options.localizer;
  return makeLocalizer(calibration, options.assumed_field.value_or(scene.field), setup);
}

TrackerOptions trackingOptions(const Scene& scene, const EvalOptions& options) {
  TrackerOptions tracking = options.tracker;
  if (!options.tracker_exposure_given)
    tracking.exposure_frames = std::min(1.0, scene.sensor.exposure_s * scene.fps);
  return tracking;
}

EvalResult evaluateScene(const Scene& scene_in, const EvalOptions& options) {
  options.check();
  const auto start = Clock::now();
  Scene scene = scene_in;
  if (options.seed) scene.seed = *options.seed;
  const std::shared_ptr<const CameraModel> camera = sceneCamera(scene);
  const RadialCalibration calibration = sceneCalibration(scene, options);
  if (!options.calib_path.empty()) {
    calibration.checkFrame(scene.source + "'s frames", camera->width(), camera->height(),
                           options.calib_path);
  }
  const Localizer localizer = sceneLocalizer(scene, calibration, options);

  EvalResult result;
  result.scene_path = scene.source;
  result.scene_name = std::filesystem::path(scene.source).stem().string();
  result.canny_backend = cannyBackendName(options.localizer.canny.backend);
  result.opencl_device =
      options.localizer.canny.backend == CannyBackend::kOpenCl ? openClDeviceName() : "";
  result.calib_max_error_m =
      calibrationFloorErrorM(*camera, calibration, options.calib_max_distance_m);
  result.seed = scene.seed;
  result.right = options.right;

  result.records = selectedFrames(scene, options);
  const std::size_t n = result.records.size();

  EvalFrames source(scene, options, result.records);
  result.gl = source.gl();
  std::vector<std::string> devices(n);
  const auto renderFrame = [&](std::size_t k) {
    return source.frame(k, &result.records[k], &result.frames_rendered);
  };
  const auto report = [&](std::size_t done) {
    if (options.progress)
      options.progress(static_cast<int>(done), static_cast<int>(n),
                       std::chrono::duration<double>(Clock::now() - start).count());
  };

  // Track mode: the scene's other sensors, and one tracker over the frames in order.
  const std::vector<Pose2> motions =
      options.track && scene.odometry
          ? simulateOdometry(scene.trajectory, scene.kidnaps, *scene.odometry, scene.seed)
          : std::vector<Pose2>{};
  const std::vector<double> headings =
      options.track && scene.heading_sensor
          ? simulateHeading(scene.trajectory, *scene.heading_sensor, scene.seed)
          : std::vector<double>{};
  std::optional<Tracker> tracker;
  if (options.track)
    tracker.emplace(localizer, trackingOptions(scene, options), options.start_half);
  // The center check's frames: about twice as many as it fits, evenly spread.
  const bool check = options.check_center && !options.track;
  const std::size_t stride = std::max<std::size_t>(1, n / (2 * kCenterCheckMaxFrames));
  std::vector<std::optional<RefineFrame>> kept(check ? n : 0);
  const auto process = [&](std::size_t k, const cv::Mat& image) {
    if (!tracker) {
      localizeInto(localizer, image, &result.records[k], &devices[k],
                   check && k % stride == 0 ? &kept[k] : nullptr);
      return;
    }
    std::optional<Pose2> odometry;
    if (k > 0 && !motions.empty()) odometry = motions[k];
    std::optional<HeadingReading> heading;
    if (!headings.empty())
      heading = HeadingReading{headings[k], scene.heading_sensor->sigma_deg * kRadPerDeg};
    trackInto(*tracker, image, odometry, heading, &result.records[k], &devices[k]);
  };
  // The renderer (one GL context) on this thread, localizers on the others; the tracker,
  // whose frames depend on each other, on one.
  renderAndProcess(n,
                   options.threads == 0 ? 0
                   : options.track      ? 1
                                        : options.threads,
                   renderFrame, process, report);
  if (!devices.empty()) result.canny_device = devices.front();
  if (check) {
    std::vector<RefineFrame> frames;
    for (std::optional<RefineFrame>& f : kept)
      if (f) frames.push_back(std::move(*f));
    result.center_check = checkCenter(calibration, localizer.grid(), frames);
  }

  result.track = options.track;
  result.unfolded = options.track;
  result.mode = options.track ? "track" : "frames";
  summarizeRecords(&result);
  summarizeTimes(&result);
  if (options.track) result.track_summary = trackSummary(result, scene);
  source.handBack();
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace omnipitch
