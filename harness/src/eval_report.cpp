#include "omnipitch/harness/eval_report.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <variant>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/report/plot.hpp"

namespace omnipitch {
namespace {

namespace fs = std::filesystem;
using Style = PlotSeries::Style;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string pct(const ScoreSummary& s) {
  return s.frames > 0 ? fmt::format("{:.{}f}", 100.0 * s.success_rate, 1) + " %" : "–";
}

std::string stat(const ErrorStats& s, double scale, int decimals) {
  return s.count > 0 ? fmt::format("{:.{}f}", s.median * scale, decimals) + " / " +
                           fmt::format("{:.{}f}", s.p95 * scale, decimals) + " / " +
                           fmt::format("{:.{}f}", s.max * scale, decimals)
                     : "–";
}

// The field's lines, drawn under a top view.
Plot::Painter fieldPainter(const FieldSpec& spec) {
  return [spec](cv::Mat& img, const Plot::ToPixel& to) {
    drawFieldLines(img, FieldModel(spec), to, cv::Scalar(150, 200, 150));
  };
}

// The pose of the pair nearer the truth: what the folded errors score.
const Pose2& nearerOfPair(const FrameRecord& f) {
  return f.score.twin_nearer ? f.twin : f.estimate;
}

// Track mode: the unfolded position error against time, coloured by the tracker's status,
// with the kidnaps marked.
void writeTrackPlot(const EvalResult& r, const fs::path& dir) {
  const double top = 1.0;
  PlotSeries tracking{"tracking", {}, plot_colors::kBlue, Style::kDots, 2};
  PlotSeries relocalized{"relocalized", {}, plot_colors::kGreen, Style::kDots, 5};
  PlotSeries lost{"lost", {}, plot_colors::kRed, Style::kDots, 3};
  PlotSeries none{"no pose yet", {}, plot_colors::kGrey, Style::kDots, 3};
  PlotSeries kidnap{"kidnap", {}, plot_colors::kPurple, Style::kLine, 1};
  for (const FrameRecord& f : r.records) {
    const Eigen::Vector2d p(f.frame, f.ok ? std::min(top, f.score.absolute.position_m) : top);
    if (!f.ok || !f.status || *f.status == TrackStatus::kInitializing)
      none.points.push_back(p);
    else if (*f.status == TrackStatus::kRelocalized)
      relocalized.points.push_back(p);
    else if (*f.status == TrackStatus::kLost)
      lost.points.push_back(p);
    else
      tracking.points.push_back(p);
  }
  for (const KidnapRecovery& k : r.track_summary.kidnaps) {
    kidnap.points.emplace_back(k.frame, 0.0);
    kidnap.points.emplace_back(k.frame, top);
    kidnap.points.emplace_back(kNaN, kNaN);
  }
  Plot p(r.scene_name + ": unfolded position error against time (clipped at 1 m)", "frame", "m");
  p.add(tracking).add(relocalized).add(lost).add(none).add(kidnap).yRange(0, top * 1.05);
  writePlot((dir / "track.png").string(), p, 1100, 420);

  // The odometry's calibration as the lines estimate it, and the frames of a slip.
  PlotSeries scale_x{"scale along x", {}, plot_colors::kBlue, Style::kLine, 2};
  PlotSeries scale_y{"scale along y", {}, plot_colors::kGreen, Style::kLine, 2};
  PlotSeries slips{"slip seen", {}, plot_colors::kRed, Style::kDots, 3};
  for (const FrameRecord& f : r.records) {
    if (!f.ok) continue;
    scale_x.points.emplace_back(f.frame, f.odometry_scale.x());
    scale_y.points.emplace_back(f.frame, f.odometry_scale.y());
    if (f.slipping) slips.points.emplace_back(f.frame, f.odometry_scale.x());
  }
  Plot o(r.scene_name + ": the odometry's scale (reported / true motion) the tracker estimates",
         "frame", "scale");
  o.add(scale_x).add(scale_y).add(slips);
  writePlot((dir / "odometry.png").string(), o, 1100, 360);
}

// The field from above: true path, estimates, frames without a pose.
void writePathsPlot(const EvalResult& r, const FieldSpec& field, const fs::path& dir) {
  const std::string name = r.scene_name;
  PlotSeries truth{"true path", {}, plot_colors::kBlack, Style::kLine, 2};
  PlotSeries est{r.unfolded ? "estimate" : "estimate (nearer of the pair)",
                 {},
                 plot_colors::kBlue,
                 Style::kDots,
                 2};
  PlotSeries miss{"no pose (at the true pose)", {}, plot_colors::kRed, Style::kDots, 3};
  for (const FrameRecord& f : r.records) {
    // Break the path where the robot jumps (independent frames, as in a stress scene).
    if (!truth.points.empty() && truth.points.back().allFinite() &&
        (f.truth.t - truth.points.back()).norm() > 1.0)
      truth.points.emplace_back(kNaN, kNaN);
    truth.points.push_back(f.truth.t);
    if (f.ok)
      est.points.push_back(r.unfolded ? f.estimate.t : nearerOfPair(f).t);
    else
      miss.points.push_back(f.truth.t);
  }
  const double hx = field.length_m / 2 + field.border_m, hy = field.width_m / 2 + field.border_m;
  Plot p(name + ": paths on the field", "x (m)", "y (m)");
  // Two metres of headroom above the field keep the legend off its lines.
  p.xRange(-hx, hx).yRange(-hy, hy + 2.0).equalAspect().backdrop(fieldPainter(field));
  p.add(truth).add(est).add(miss);
  writePlot((dir / "paths.png").string(), p, 1100, 760);
}

// The center spot in the robot frame over time (the reference paper's Fig. 4).
void writeCenterPlot(const EvalResult& r, const fs::path& dir) {
  const std::string name = r.scene_name;
  PlotSeries tx{"true x", {}, plot_colors::kBlue, Style::kLine, 2};
  PlotSeries ty{"true y", {}, plot_colors::kOrange, Style::kLine, 2};
  PlotSeries ex{"estimated x", {}, plot_colors::kPurple, Style::kDots, 2};
  PlotSeries ey{"estimated y", {}, plot_colors::kRed, Style::kDots, 2};
  for (const FrameRecord& f : r.records) {
    tx.points.emplace_back(f.frame, f.true_center_m.x());
    ty.points.emplace_back(f.frame, f.true_center_m.y());
    if (!f.ok) continue;
    ex.points.emplace_back(f.frame, f.estimated_center_m.x());
    ey.points.emplace_back(f.frame, f.estimated_center_m.y());
  }
  Plot p(name + ": the center spot seen from the robot", "frame", "robot frame (m)");
  p.add(tx).add(ty).add(ex).add(ey);
  writePlot((dir / "center.png").string(), p);
}

// Errors against frame: position above, heading below; off-scale values at the top.
void writeErrorsPlot(const EvalResult& r, const fs::path& dir) {
  const std::string name = r.scene_name;
  const double pos_top = std::max(
      0.1, std::min(1.0, r.summary.position_m.count ? 1.5 * r.summary.position_m.p95 : 1.0));
  const double head_top = std::max(
      1.0, std::min(20.0, r.summary.heading_deg.count ? 1.5 * r.summary.heading_deg.p95 : 20.0));
  const std::string kind = r.unfolded ? "unfolded" : "folded";
  PlotSeries pos{kind + " position error", {}, plot_colors::kBlue, Style::kDots, 2};
  PlotSeries head{kind + " heading error", {}, plot_colors::kOrange, Style::kDots, 2};
  PlotSeries miss_p{"no pose", {}, plot_colors::kRed, Style::kDots, 3};
  PlotSeries miss_h = miss_p;
  for (const FrameRecord& f : r.records) {
    if (f.ok) {
      const PoseErrors& e = countedErrors(f, r.unfolded);
      pos.points.emplace_back(f.frame, std::min(pos_top, e.position_m));
      head.points.emplace_back(f.frame, std::min(head_top, e.heading_deg));
    } else {
      miss_p.points.emplace_back(f.frame, pos_top);
      miss_h.points.emplace_back(f.frame, head_top);
    }
  }
  Plot a(
      name + ": position error per frame (clipped at " + fmt::format("{:.{}f}", pos_top, 2) + " m)",
      "frame", "m");
  a.add(pos).add(miss_p).yRange(0, pos_top * 1.05);
  Plot b(name + ": heading error per frame (clipped at " + fmt::format("{:.{}f}", head_top, 1) +
             " deg)",
         "frame", "deg");
  b.add(head).add(miss_h).yRange(0, head_top * 1.05);
  writeStackedPlots((dir / "errors.png").string(), {a, b});
}

// Against the circle's visibility: errors above, success rate per bin below.
void writeVisibilityPlot(const EvalResult& r, const fs::path& dir) {
  const std::string name = r.scene_name;
  const double pos_top = 0.5;
  PlotSeries pos{
      std::string(r.unfolded ? "unfolded" : "folded") + " position error (clipped at 0.5 m)",
      {},
      plot_colors::kBlue,
      Style::kDots,
      2};
  PlotSeries miss{"no pose", {}, plot_colors::kRed, Style::kDots, 3};
  for (const FrameRecord& f : r.records) {
    if (f.ok)
      pos.points.emplace_back(100 * f.circle_visible,
                              std::min(pos_top, countedErrors(f, r.unfolded).position_m));
    else
      miss.points.emplace_back(100 * f.circle_visible, pos_top);
  }
  Plot a(name + ": position error against center-circle visibility", "circle visible (%)", "m");
  a.add(pos).add(miss).xRange(-2, 102).yRange(0, pos_top * 1.05);
  PlotSeries rate{"success rate per visibility bin", {}, plot_colors::kGreen, Style::kLine, 2};
  PlotSeries dots{"", {}, plot_colors::kGreen, Style::kDots, 4};
  for (const VisibilityBin& bin : r.by_visibility) {
    if (bin.summary.frames == 0) continue;
    const Eigen::Vector2d p(50 * (bin.min + bin.max), 100 * bin.summary.success_rate);
    rate.points.push_back(p);
    dots.points.push_back(p);
  }
  Plot b(name + ": success rate against center-circle visibility", "circle visible (%)",
         "success (%)");
  b.add(rate).add(dots).xRange(-2, 102).yRange(0, 105).legendBottom();
  b.horizontalLine(50, "50 %", plot_colors::kGrey);
  writeStackedPlots((dir / "visibility.png").string(), {a, b});
}

void writePlots(const EvalResult& r, const FieldSpec& field, const fs::path& dir) {
  writePathsPlot(r, field, dir);
  writeCenterPlot(r, dir);
  writeErrorsPlot(r, dir);
  writeVisibilityPlot(r, dir);
}

std::string summaryRows(const ScoreSummary& s, const std::string& what) {
  std::ostringstream m;
  m << "| " << what << " | " << s.frames << " | " << s.with_pose << " | " << pct(s) << " | "
    << stat(s.position_m, 100, 1) << " | " << stat(s.heading_deg, 1, 2) << " |\n";
  return m.str();
}

// After the summary: the right half over time and the kidnaps (track mode), the right
// half's share (unfolded), or the absolute errors (folded).
std::string halvesMarkdown(const EvalResult& r) {
  std::ostringstream m;
  if (r.track) {
    const TrackSummary& t = r.track_summary;
    m << "\n## Over time\n\n"
      << "On the right half: " << fmt::format("{:.1f}", 100 * r.right_half_share)
      << " % of the frames, " << fmt::format("{:.1f}", 100 * t.right_half_share_after_1s)
      << " % after the first second; on the wrong half "
      << fmt::format("{:.1f}", 100 * r.wrong_half_share) << " %, the half unknown (neither "
      << "right nor wrong) " << fmt::format("{:.1f}", 100 * r.half_unknown_share)
      << " %. The odometry as the lines calibrate it, at the end: scale "
      << fmt::format("{:.4f} / {:.4f} (x / y), drift {:+.3f} deg/m; {} frames in a slip",
                     t.odometry_scale.x(), t.odometry_scale.y(),
                     t.odometry_drift_rad_per_m * kDegPerRad, t.frames_slipping)
      << ". Frames lost: " << t.frames_lost << "; relocalized: " << t.relocalizations << ".\n\n";
    if (!t.kidnaps.empty()) {
      m << "| kidnap at frame | onto | frames to recovery |\n|---|---|---|\n";
      for (const KidnapRecovery& k : t.kidnaps) {
        m << "| " << k.frame << " | " << (k.mirrored ? "the mirrored pose" : "another pose")
          << " | "
          << (k.frames_to_recovery < 0 ? std::string("never")
                                       : std::to_string(k.frames_to_recovery))
          << " |\n";
      }
      m << "\n";
    }
    m << "![track](track.png)\n\n![odometry](odometry.png)\n\n";
  } else if (r.unfolded) {
    m << "\nOn the right half: " << fmt::format("{:.1f}", 100 * r.right_half_share)
      << " % of the frames; on the wrong half " << fmt::format("{:.1f}", 100 * r.wrong_half_share)
      << " %, the half unknown (neither right nor wrong) "
      << fmt::format("{:.1f}", 100 * r.half_unknown_share) << " %.\n\n";
  } else {
    m << "\nAbsolute errors (the pose ranked first, not folded): position "
      << stat(r.summary.absolute_position_m, 100, 1) << " cm, heading "
      << stat(r.summary.absolute_heading_deg, 1, 2) << "°.\n\n";
  }
  return m.str();
}

// report.md: what was run, the summary, the halves, by visibility, the time, the plots.
std::string reportMarkdown(const EvalResult& r) {
  std::ostringstream m;
  if (r.mode == "score") {
    m << "# Scores of `" << r.scene_path << "`\n\n"
      << r.summary.frames
      << " frames of the truth, each scored with the pose the file gives for it";
  } else {
    m << "# Evaluation of `" << r.scene_path << "`\n\n"
      << r.summary.frames << " frames, seed " << r.seed << ", rendered with OpenGL " << r.gl
      << ", Canny on " << r.canny_device;
  }
  m << ". A frame is a success when the localizer gives a pose within "
    << fmt::format("{:.{}f}", r.right.position_m, 2) << " m and "
    << fmt::format("{:.{}f}", r.right.heading_deg, 1)
    << "° of the truth; a frame without a pose is a failure. "
    << (r.track      ? "Track mode: the frames in order through the tracker, with the scene's "
                       "odometry and heading sensor where it has them; errors are unfolded (the "
                       "pose itself: on the wrong half it is metres off)"
        : r.unfolded ? "Errors are unfolded (the pose itself: on the wrong half it is metres off)"
                     : "Errors are folded over the field's center symmetry (of the pose and its "
                       "twin, the one nearer the true heading)")
    << ", given as median / 95th percentile / max over the frames with a pose.\n\n"
    << "| frames | count | with a pose | success | position error (cm) | heading error (°) |\n"
    << "|---|---|---|---|---|---|\n"
    << summaryRows(r.summary, "all")
    << summaryRows(r.visible,
                   "circle ≥ " + fmt::format("{:.{}f}", 100 * kVisibleCircle, 0) + " % visible");
  m << halvesMarkdown(r);
  m << "## By center-circle visibility\n\n"
    << "| visible | frames | with a pose | success | position error (cm) | heading error (°) |\n"
    << "|---|---|---|---|---|---|\n";
  for (const VisibilityBin& b : r.by_visibility) {
    m << summaryRows(b.summary, fmt::format("{:.{}f}", 100 * b.min, 0) + " – " +
                                    fmt::format("{:.{}f}", 100 * b.max, 0) + " %");
  }
  m << "\n## By distance from the center spot\n\n"
    << "| distance | frames | with a pose | success | position error (cm) | heading error (°) |\n"
    << "|---|---|---|---|---|---|\n";
  for (const DistanceBin& b : r.by_distance) {
    m << summaryRows(b.summary, fmt::format("{:.0f} – {:.0f} m", b.min_m, b.max_m));
  }
  if (r.mode != "score") {
    m << "\n## Time per frame (medians)\n\n"
      << "render " << fmt::format("{:.{}f}", r.render_ms, 1) << " ms, Canny "
      << fmt::format("{:.{}f}", r.canny_ms, 2) << " ms, " << (r.track ? "tracker" : "localizer")
      << " after Canny " << fmt::format("{:.{}f}", r.localize_ms, 2) << " ms; the whole run "
      << fmt::format("{:.{}f}", r.wall_s, 1) << " s ("
      << fmt::format("{:.{}f}", r.summary.frames / std::max(1e-9, r.wall_s), 1)
      << " frames/s, rendering and localization overlapping).\n\n";
  }
  m << (r.mode == "score" ? "\n" : "") << "## Plots\n\n"
    << "![paths](paths.png)\n\n![center](center.png)\n\n![errors](errors.png)\n\n"
    << "![visibility](visibility.png)\n";
  return m.str();
}

}  // namespace

void writeEvalReport(const EvalResult& r, const FieldSpec& field, const std::string& dir_name) {
  const fs::path dir(dir_name);
  OutputFolder folder(dir_name);
  writeFileAtomically((dir / "frames.csv").string(), framesCsv(r));
  writePlots(r, field, dir);
  if (r.track) writeTrackPlot(r, dir);
  writeFileAtomically((dir / "report.md").string(), reportMarkdown(r));
  // Last: summary.json is the contract other tools read, so a folder that has it is whole.
  writeFileAtomically((dir / "summary.json").string(), summaryJson(r).dump(2) + "\n");
  folder.keep();
}

std::string comparisonMarkdown(const std::vector<EvalResult>& results) {
  std::ostringstream m;
  m << "# Evaluation of " << results.size() << " scenes\n\n"
    << "Success: a pose within the thresholds of each scene's report; errors folded, median / "
       "p95 / max over the frames with a pose.\n\n"
    << "| scene | frames | success | position error (cm) | heading error (°) | success, circle ≥ "
    << fmt::format("{:.{}f}", 100 * kVisibleCircle, 0)
    << " % visible | report |\n|---|---|---|---|---|---|---|\n";
  for (const EvalResult& r : results) {
    m << "| " << r.scene_name << " | " << r.summary.frames << " | " << pct(r.summary) << " | "
      << stat(r.summary.position_m, 100, 1) << " | " << stat(r.summary.heading_deg, 1, 2) << " | "
      << pct(r.visible) << " (" << r.visible.frames << " frames) | [report](" << r.scene_name
      << "/report.md) |\n";
  }
  return m.str();
}

std::string summaryTable(const std::vector<EvalResult>& results) {
  std::string t = fmt::format("{:<20} {:>7} {:>9} {:>22} {:>22} {:>9}\n", "scene", "frames",
                              "success", "pos cm med/p95/max", "head deg med/p95/max", "frames/s");
  for (const EvalResult& r : results) {
    t +=
        fmt::format("{:<20} {:>7} {:>9} {:>22} {:>22} {:>9.1f}\n", r.scene_name, r.summary.frames,
                    pct(r.summary), stat(r.summary.position_m, 100, 1),
                    stat(r.summary.heading_deg, 1, 2), r.summary.frames / std::max(1e-9, r.wall_s));
  }
  // Tracking is scored unfolded: the half matters, and so does how soon a kidnap is over.
  for (const EvalResult& r : results) {
    if (!r.track) continue;
    const TrackSummary& k = r.track_summary;
    t += fmt::format(
        "{}: tracked, errors unfolded; on the right half in {:.1f} % of the frames ({:.1f} % "
        "after the first second), {} lost, {} relocalized\n",
        r.scene_name, 100 * r.right_half_share, 100 * k.right_half_share_after_1s, k.frames_lost,
        k.relocalizations);
    for (const KidnapRecovery& kidnap : k.kidnaps) {
      t += fmt::format("{}: kidnap at frame {} onto {}: {}\n", r.scene_name, kidnap.frame,
                       kidnap.mirrored ? "the mirrored pose" : "another pose",
                       kidnap.frames_to_recovery < 0
                           ? std::string("never right again")
                           : fmt::format("right again after {} frames", kidnap.frames_to_recovery));
    }
  }
  return t;
}

}  // namespace omnipitch
