// `omnipitch track`: localization over time on a sequence of omni frames, with the robot's
// odometry and heading sensor when it has them.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <ostream>

#include "commands.hpp"
#include "frame_source.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/harness/odometry_noise.hpp"
#include "omnipitch/harness/pose_csv.hpp"
#include "omnipitch/harness/track_csv.hpp"
#include "omnipitch/report/table.hpp"
#include "omnipitch/tracker/tracker.hpp"

namespace omnipitch {
namespace {

struct TrackOptions {
  FrameSourceOptions source;
  std::string odometry_csv, heading_csv, initial, start_half = "own", format = "csv";
  std::vector<std::string> images;
  TrackerOptions tracker;
};

struct TrackRow {
  std::string image;
  TrackResult r;
};

// The output's columns, for CSV and JSON lines alike.
Table<TrackRow> trackTable() {
  using R = TrackRow;
  const double deg = kDegPerRad;
  const auto pose = [](std::function<double(const R&)> get, int decimals) {
    return [get = std::move(get), decimals](const R& row) {
      return row.r.ok ? Cell(get(row), decimals) : Cell();
    };
  };
  const auto sigma = [](int i, double scale, int decimals) {
    return [i, scale, decimals](const R& row) {
      return row.r.ok ? Cell(scale * std::sqrt(row.r.covariance(i, i)), decimals) : Cell();
    };
  };
  return Table<R>({
      {"image", [](const R& row) { return Cell::text(row.image); }},
      {"status", [](const R& row) { return Cell::text(trackStatusText(row.r.status)); }},
      {"ok", [](const R& row) { return Cell::flag(row.r.ok); }},
      {"x_m", pose([](const R& row) { return row.r.field_from_robot.x(); }, 4)},
      {"y_m", pose([](const R& row) { return row.r.field_from_robot.y(); }, 4)},
      {"theta_deg", pose([deg](const R& row) { return row.r.field_from_robot.theta * deg; }, 3)},
      {"sigma_x_m", sigma(0, 1.0, 4)},
      {"sigma_y_m", sigma(1, 1.0, 4)},
      {"sigma_theta_deg", sigma(2, deg, 3)},
      {"cov_xy_m2", pose([](const R& row) { return row.r.covariance(0, 1); }, 7)},
      {"half_probability",
       pose([](const R& row) { return row.r.hypotheses.front().probability; }, 4)},
      {"half",
       [](const R& row) {
         return row.r.ok ? Cell::text(row.r.half_known ? "known" : "unknown") : Cell();
       }},
      {"odometry_scale_x", pose([](const R& row) { return row.r.odometry_scale.x(); }, 4)},
      {"odometry_scale_y", pose([](const R& row) { return row.r.odometry_scale.y(); }, 4)},
      {"odometry_drift_deg_per_m",
       pose([deg](const R& row) { return row.r.odometry_drift_rad_per_m * deg; }, 3)},
      {"slipping", [](const R& row) { return Cell::flag(row.r.slipping); }},
      {"corrected", [](const R& row) { return Cell::flag(row.r.corrected); }},
      {"solved", [](const R& row) { return Cell::flag(row.r.solved); }},
      {"canny_device", [](const R& row) { return Cell::text(row.r.observation.device); }},
      {"canny_ms", [](const R& row) { return Cell(row.r.observation.ms.canny, 2); }},
      {"after_canny_ms",
       [](const R& row) { return Cell(row.r.observation.ms.afterCanny() + row.r.track_ms, 2); }},
  });
}

int runTrack(const TrackOptions& o, const CliIo& io) {
  const int n = static_cast<int>(o.images.size());
  std::vector<std::optional<Pose2>> odometry(o.images.size());
  std::vector<std::optional<HeadingReading>> heading(o.images.size());
  if (!o.odometry_csv.empty()) odometry = readOdometryCsv(o.odometry_csv, n);
  if (!o.heading_csv.empty()) heading = readHeadingCsv(o.heading_csv, n);
  FrameSource source(o.source);
  std::optional<Pose2> initial;
  if (!o.initial.empty()) {
    initial = parsePoseTriple(o.initial, "--initial");
    // A start pose lies on the field or its surroundings (the border).
    const FieldSpec& f = source.field();
    const double hx = f.length_m / 2 + f.border_m, hy = f.width_m / 2 + f.border_m;
    if (!(std::abs(initial->t.x()) <= hx && std::abs(initial->t.y()) <= hy)) {
      throw InputError(fmt::format(
          "--initial {}: the pose lies off the field and its surroundings (|x| <= {:g} m, "
          "|y| <= {:g} m for {})",
          o.initial, hx, hy, o.source.field_path));
    }
  }
  std::unique_ptr<Tracker> tracker;
  const Table<TrackRow> table = trackTable();
  const TableFormat format = o.format == "csv" ? TableFormat::kCsv : TableFormat::kJsonLines;
  io.out << table.header(format);
  std::vector<RefineFrame> check_frames;  // for the calibration's check at the end
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    const cv::Mat frame = source.read(o.images[i]);
    if (!tracker) {
      if (initial) {
        tracker = std::make_unique<Tracker>(source.localizer(), *initial, o.tracker);
      } else {
        tracker =
            std::make_unique<Tracker>(source.localizer(), o.tracker,
                                      o.start_half == "any" ? StartHalf::kAny : StartHalf::kOwn);
      }
    }
    const TrackRow row{o.images[i],
                       tracker->track(frame, i > 0 ? odometry[i] : std::nullopt, heading[i])};
    // The lines that corrected the pose, at it: what the calibration's check fits.
    if (row.r.corrected)
      check_frames.push_back({"", keptEdgePixels(row.r.observation), row.r.field_from_robot});
    io.out << table.line(row, format);
  }
  warnIfCalibrationOff(source, check_frames, io.err);
  return kExitOk;
}

}  // namespace

void addTrackCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* cmd = app.add_subcommand(
      "track",
      "Track the pose over a sequence of omni frames (in order): one line per frame with the "
      "pose, its status, covariance and the belief in its half (CSV, or JSON lines with the "
      "CSV's columns as keys)");
  addFrameSourceOptions(cmd, o->source);
  cmd->add_option("--odometry", o->odometry_csv,
                  "CSV frame,dx_m,dy_m,dtheta_deg: the motion since the previous frame in its "
                  "robot frame, one row per frame (the frame alone: none that frame)");
  cmd->add_option("--heading", o->heading_csv,
                  "CSV frame,theta_deg,sigma_deg: an absolute heading sensor, one row per frame "
                  "(the frame alone: no reading)");
  CLI::Option* initial = cmd->add_option(
      "--initial", o->initial, "X,Y,THETA_DEG: the start pose, known (e.g. the kick-off spot)");
  initial->check(checkedBy([](const std::string& value) { parsePoseTriple(value, "--initial"); },
                           "X,Y,THETA_DEG"));
  cmd->add_option("--start-half", o->start_half,
                  "own: the robot starts on its own half (x < 0), the default; any: either, "
                  "undecided until a heading reading decides")
      ->check(CLI::IsMember({"own", "any"}))
      ->excludes(initial);
  cmd->add_option("--format", o->format, "output: csv or jsonl")
      ->check(CLI::IsMember({"csv", "jsonl"}));
  cmd->add_option("FRAME", o->images, "omni frames (PNG, JPEG or BMP), in order")->required();
  // The tracker's options, one flag each (the sweep's tracker.NAME paths).
  for (const TrackerOptionField& field : trackerOptionFields()) {
    std::string flag = "--" + field.name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    cmd->add_option_function<double>(
           flag,
           [o, field, flag](const double& v) {
             try {
               field.set(o->tracker, v);
             } catch (const InputError& e) {
               throw CLI::ValidationError(flag, e.what());
             }
           },
           fmt::format("tracker: {} ({}; default {:g})", field.help, field.unit,
                       field.get(TrackerOptions{})))
        ->group("Tracker options")
        ->type_name(field.whole != nullptr ? "N" : "NUMBER");
  }
  cmd->callback([&action, &io, o] {
    action = [&io, o] {
      o->tracker.check();  // before any frame is read
      return runTrack(*o, io);
    };
  });
}

void addOdometryNoiseCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto truth = std::make_shared<std::string>(), odometry = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "odometry-noise",
      "Fit the tracker's odometry noise to a recorded sequence with truth: prints track's "
      "--odometry-* flags with the values that make the wheels' errors most likely");
  cmd->add_option("--truth", *truth, "CSV frame,x_m,y_m,theta_deg: the true poses (render's)")
      ->required();
  cmd->add_option("--odometry", *odometry,
                  "CSV frame,dx_m,dy_m,dtheta_deg: the readings, as track --odometry takes them")
      ->required();
  cmd->callback([&action, &io, truth, odometry] {
    action = [&io, truth, odometry] {
      const std::vector<Pose2> poses = readTruthCsv(*truth);
      const OdometryNoiseFit f =
          fitOdometryNoise(poses, readOdometryCsv(*odometry, static_cast<int>(poses.size())));
      io.out << fmt::format(
          "fitted on {} frames of {} against {} (the tracker's model, tracker/tracker.hpp):\n"
          "  --odometry-sigma-m-per-m {:.4g} --odometry-sigma-rad-per-rad {:.4g} "
          "--odometry-sigma-rad-per-m {:.4g} --odometry-floor-m {:.3g} --odometry-floor-rad "
          "{:.3g}\n"
          "systematic, taken out before the noise (the tracker estimates it itself from the "
          "lines: --odometry-scale-sigma, --odometry-drift-sigma-rad-per-m): the wheels "
          "report {:.4f} / {:.4f} times the true motion along x / y, the heading drifts "
          "{:+.3f} deg per metre\n",
          f.frames, *odometry, *truth, f.sigma_m_per_m, f.sigma_rad_per_rad, f.sigma_rad_per_m,
          f.floor_m, f.floor_rad, f.scale_x, f.scale_y, f.drift_rad_per_m * kDegPerRad);
      return kExitOk;
    };
  });
}

}  // namespace omnipitch
