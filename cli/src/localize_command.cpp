// `omnipitch localize`: the paper's localizer on omni frames, rendered or real.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "commands.hpp"
#include "frame_source.hpp"
#include "omnipitch/calib/center_check.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/harness/localize_debug.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/report/table.hpp"

namespace omnipitch {
namespace {

struct LocalizeOptions {
  FrameSourceOptions source;
  std::string format = "csv", debug_dir;
  std::vector<std::string> images;
  bool force = false;
};

// One image's result: a row of the output.
struct LocalizeRow {
  std::string image;
  Localization r;
};

// The output's columns, for CSV and JSON lines alike.
Table<LocalizeRow> localizeTable() {
  using R = LocalizeRow;
  const double deg = kDegPerRad;
  // A value of the pose: empty without one.
  const auto pose = [](std::function<double(const R&)> get, int decimals) {
    return [get = std::move(get), decimals](const R& row) {
      return row.r.estimate.ok ? Cell(get(row), decimals) : Cell();
    };
  };
  // A figure of the model fit: empty without a pose or without points on the field.
  const auto fit = [](double ModelFit::*member, int decimals) {
    return [member, decimals](const R& row) {
      return row.r.estimate.ok && row.r.fit.on_field > 0 ? Cell(row.r.fit.*member, decimals)
                                                         : Cell();
    };
  };
  const auto ms = [](double StageTimes::*member) {
    return [member](const R& row) { return Cell(row.r.ms.*member, 2); };
  };
  return Table<R>({
      {"image", [](const R& row) { return Cell::text(row.image); }},
      {"ok", [](const R& row) { return Cell::flag(row.r.estimate.ok); }},
      {"x_m", pose([](const R& row) { return row.r.estimate.field_from_robot.x(); }, 4)},
      {"y_m", pose([](const R& row) { return row.r.estimate.field_from_robot.y(); }, 4)},
      {"theta_deg",
       pose([deg](const R& row) { return row.r.estimate.field_from_robot.theta * deg; }, 3)},
      {"twin_x_m", pose([](const R& row) { return row.r.estimate.twin.x(); }, 4)},
      {"twin_y_m", pose([](const R& row) { return row.r.estimate.twin.y(); }, 4)},
      {"twin_theta_deg", pose([deg](const R& row) { return row.r.estimate.twin.theta * deg; }, 3)},
      {"confidence",
       [](const R& row) { return Cell(row.r.estimate.ok ? row.r.estimate.confidence : 0.0, 3); }},
      {"fit_median_m", fit(&ModelFit::median_distance_m, 4)},
      {"fit_p90_m", fit(&ModelFit::p90_distance_m, 4)},
      {"fit_within_15cm", fit(&ModelFit::within_15cm, 3)},
      {"line_support",
       [](const R& row) { return row.r.estimate.ok ? Cell(row.r.support.share, 3) : Cell(); }},
      {"near_lines",
       [](const R& row) { return row.r.estimate.ok ? Cell::whole(row.r.near_lines) : Cell(); }},
      {"reason", [](const R& row) { return Cell::text(poseFailureText(row.r.estimate.failure)); }},
      // The lines the model lacks at the fitted pose, refused or not: how many points, how
      // far beyond the outer lines and beyond which (a field spec too small, or an edge).
      {"lines_beyond",
       [](const R& row) {
         return row.r.hypotheses.empty() ? Cell() : Cell::whole(row.r.beyond.points);
       }},
      {"beyond_m",
       [](const R& row) {
         return row.r.beyond.points > 0 ? Cell(row.r.beyond.median_outside_m, 3) : Cell();
       }},
      {"beyond_side", [](const R& row) { return Cell::text(row.r.beyond.side); }},
      {"canny_device", [](const R& row) { return Cell::text(row.r.device); }},
      {"canny_ms", ms(&StageTimes::canny)},
      {"chains_ms", ms(&StageTimes::chains)},
      {"segments_ms", ms(&StageTimes::segments)},
      {"rectify_ms", ms(&StageTimes::rectify)},
      {"hough_ms", ms(&StageTimes::hough)},
      {"principal_ms", ms(&StageTimes::principal)},
      {"circle_ms", ms(&StageTimes::circle)},
      {"pose_ms", ms(&StageTimes::pose)},
      {"lines_ms", ms(&StageTimes::lines)},
      {"fit_ms", ms(&StageTimes::fit)},
  });
}

int runLocalize(const LocalizeOptions& o, const CliIo& io) {
  std::optional<OutputFolder> debug_dir;
  if (!o.debug_dir.empty()) debug_dir.emplace(o.debug_dir, FolderClaim{"localize", o.force});
  FrameSource source(o.source);
  const Table<LocalizeRow> table = localizeTable();
  const TableFormat format = o.format == "csv" ? TableFormat::kCsv : TableFormat::kJsonLines;
  io.out << table.header(format);
  std::vector<RefineFrame> check_frames;  // for the calibration's check at the end
  for (const std::string& path : o.images) {
    const cv::Mat frame = source.read(path);
    Localization r = source.localizer().localize(frame);
    if (std::optional<RefineFrame> f = centerCheckFrame(r)) check_frames.push_back(std::move(*f));
    if (!o.debug_dir.empty()) {
      writeLocalizationDebug(o.debug_dir, std::filesystem::path(path).stem().string(), frame, r,
                             source.calibration(), source.fieldModel());
    }
    const LocalizeRow row{path, std::move(r)};
    io.out << table.line(row, format);
  }
  warnIfCalibrationOff(source, check_frames, io.err);
  if (debug_dir) debug_dir->keep();
  return kExitOk;
}

}  // namespace

void addLocalizeCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<LocalizeOptions>();
  CLI::App* cmd =
      app.add_subcommand("localize",
                         "Localize omni frames with the reference paper's method: one "
                         "line per image (CSV, or JSON lines with the CSV's columns as keys)");
  addFrameSourceOptions(cmd, o->source);
  cmd->add_option("--format", o->format, "output: csv or jsonl")
      ->check(CLI::IsMember({"csv", "jsonl"}));
  cmd->add_option(
      "--debug-dir", o->debug_dir,
      "write <image>_omni.png (segments, circle candidates, center and the field model at the "
      "estimated pose over the frame) and "
      "<image>_top.png (the field model and the rectified segments at the estimated pose)");
  addForceFlag(cmd, o->force);
  cmd->add_option("IMAGE", o->images, "omni frames (PNG, JPEG or BMP)")->required();
  cmd->callback([&action, &io, o] { action = [&io, o] { return runLocalize(*o, io); }; });
}

}  // namespace omnipitch
