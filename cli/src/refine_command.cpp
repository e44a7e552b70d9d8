// `omnipitch calib refine`: a calibration refitted on frames taken on a known field
// (calib/refine.hpp), with each frame's pose; the edge pixels are those of the segments
// that the localizer keeps, its pose at the starting calibration the start.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>

#include "commands.hpp"
#include "frame_source.hpp"
#include "omnipitch/calib/bootstrap.hpp"
#include "omnipitch/calib/calibrate.hpp"
#include "omnipitch/calib/localizing_observer.hpp"
#include "omnipitch/calib/refine.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/harness/localize_debug.hpp"

namespace omnipitch {
namespace {

struct RefineCliOptions {
  FrameSourceOptions source;
  std::vector<std::string> frames;
  std::string out, report, fit = "center,radial";
  double height_m = 0;
};

// "center,radial,tilt" into the options; throws InputError for anything else.
void parseFitList(const std::string& text, RefineOptions* options) {
  options->fit_center = options->fit_radial = options->fit_tilt = false;
  for (const std::string& item : splitList(text)) {
    if (item.empty()) {
      throw InputError("'" + text + "': an empty item; expected center, radial or tilt, " +
                       "comma-separated");
    } else if (item == "center") {
      options->fit_center = true;
    } else if (item == "radial") {
      options->fit_radial = true;
    } else if (item == "tilt") {
      options->fit_tilt = true;
    } else {
      throw InputError("'" + item + "': expected center, radial or tilt");
    }
  }
  if (!options->fit_center && !options->fit_radial && !options->fit_tilt)
    throw InputError("'" + text + "': expected center, radial or tilt, comma-separated");
}

// The report's path (`report`, or beside `out` as OUT.report.json), checked with `out` and
// `overlays` before any work: both files or neither, as far as can be known before the fit,
// and no path given twice.
std::string reportPath(const std::string& out, const std::string& report,
                       const std::string& overlays = "") {
  const std::string path =
      !report.empty()
          ? report
          : (std::filesystem::path(out).replace_extension("").string() + ".report.json");
  checkOutputFile(out, FileKind::kJson, "--out");
  checkOutputFile(path, FileKind::kJson, "--report");
  checkDistinctOutputs({{"--out", out}, {"--report", path}, {"--overlays", overlays}});
  return path;
}

std::string residualsText(const RefineResiduals& r) {
  return fmt::format("median {:5.1f} cm, p90 {:5.1f} cm, {:5.1f} % within the gate",
                     100 * r.median_m, 100 * r.p90_m, 100 * r.within_gate);
}

std::string poseText(const Pose2& p) {
  return fmt::format("({:+.3f}, {:+.3f}) m, {:+.2f} deg", p.x(), p.y(), p.theta * kDegPerRad);
}

// The report: what was asked (the CLI's inputs), what the fit found (RefineResult's JSON)
// and the two calibrations' floor distances radius by radius.
nlohmann::json reportJson(const RefineCliOptions& o, const RefineResult& r,
                          const CalibrationComparison& cmp) {
  nlohmann::json distances = nlohmann::json::array();
  for (const CalibrationComparison::Row& row : cmp.rows)
    distances.push_back(
        {{"radius_px", row.radius_px}, {"start_m", row.a_m}, {"refined_m", row.b_m}});
  nlohmann::json report = {
      {"start", o.source.calib_path.empty() ? o.source.mirror_path : o.source.calib_path},
      {"field", o.source.field_path},
      {"out", o.out},
      {"fit", o.fit}};
  report.update(toJson(r));
  report["distances"] = distances;
  return report;
}

// What the fit did and found: each gate, the center, the residuals before and after (all,
// by distance band, per frame) and the floor distance radius by radius.
void printRefineResult(const RefineResult& r, const RadialCalibration& start,
                       const CalibrationComparison& cmp, std::ostream& out) {
  for (const RefineResult::Gate& g : r.gates) {
    out << fmt::format(
        "round {} gate {:4.1f} px: {:2d} steps, {}, last step {:.4f} px, loss {:.1f}\n", g.round,
        g.gate_px, g.steps, g.converged ? "converged" : "NOT converged", g.last_step_px, g.cost);
  }
  out << fmt::format(
      "center {:.2f}, {:.2f} px: moved ({:+.2f}, {:+.2f}) px; Canny's edge spread {:.2f} px\n",
      r.calibration.center().x(), r.calibration.center().y(), r.center_shift_px.x(),
      r.center_shift_px.y(), r.edge_spread_px);
  if (r.calibration.maxRadiusPx() < start.maxRadiusPx()) {
    out << fmt::format(
        "held to {:.1f} px (the start's reach: {:.1f} px), where the refined floor "
        "distance stops growing\n",
        r.calibration.maxRadiusPx(), start.maxRadiusPx());
  }
  if (const std::optional<ViewTilt>& t = r.calibration.tilt()) {
    out << fmt::format("view tilt {:+.3f} deg about x, {:+.3f} deg about y (viewpoint {:.3f} m)\n",
                       t->about_x_rad * kDegPerRad, t->about_y_rad * kDegPerRad,
                       t->viewpoint_height_m);
  }
  for (const std::string& why : r.left_out) out << "left out: " << why << "\n";
  out << "line edge pixels off the field's lines, before -> after:\n";
  out << "  all frames  " << residualsText(r.before) << "\n           -> " << residualsText(r.after)
      << "\n";
  for (const RefineDistanceBand& b : r.by_distance) {
    out << fmt::format("  {:4.1f} .. {:>4} m  {}\n", b.from_m,
                       std::isfinite(b.to_m) ? fmt::format("{:.0f}", b.to_m) : std::string("  "),
                       residualsText(b.before))
        << "           -> " << residualsText(b.after)
        << fmt::format(" ({} points)\n", b.after.points);
  }
  out << "per frame (pose start -> refined):\n";
  for (const RefinedFrame& f : r.frames) {
    out << fmt::format("  {}: {} -> {}\n    {}\n -> {}\n", f.name, poseText(f.start),
                       poseText(f.refined), residualsText(f.before), residualsText(f.after));
  }
  out << fmt::format(
      "{} frame(s) at {} distinct pose(s); of the line edge pixels within the last gate, {} "
      "lie {:.0f} m or more out and {:.1f} % along the field's less seen axis\n",
      r.frames.size(), r.distinct_poses, r.far_pixels, kFarM, 100 * r.minor_direction_share);
  if (const std::optional<RefineUncertainty>& u = r.uncertainty) {
    out << fmt::format(
        "how far it may be off (the refits without each pose, {} of them): center sd ({:.2f}, "
        "{:.2f}) px\n",
        u->poses, u->center_sd_px.x(), u->center_sd_px.y());
    for (const RefineUncertainty::Distance& d : u->distances)
      out << fmt::format("  floor distance at {:.0f} m: sd {:.1f} cm\n", d.distance_m,
                         100 * d.sd_m);
  }
  out << "floor distance by radius, start -> refined (m):\n";
  for (const CalibrationComparison::Row& row : cmp.rows) {
    out << fmt::format("  {:6.1f} px: {:6.3f} -> {:6.3f} ({:+.1f} cm)\n", row.radius_px, row.a_m,
                       row.b_m, 100 * (row.b_m - row.a_m));
  }
}

int runRefine(const RefineCliOptions& o, const CliIo& io) {
  RefineOptions options;
  parseFitList(o.fit, &options);
  options.viewpoint_height_m = o.height_m;
  options.jackknife = true;
  const std::string report_path = reportPath(o.out, o.report);

  FrameSource source(o.source);
  // The frames' size, checked against the mirror's or the calibration's; the result is
  // for frames of that size.
  const cv::Mat first = source.read(o.frames.front());
  RadialCalibration start = source.calibration();
  start.setImageSize(Eigen::Vector2i(first.cols, first.rows));
  std::size_t calls = 0;
  // Every round localizes each frame at the calibration so far.
  const auto heard = [&](std::size_t i, const Localization& r,
                         const std::optional<RefineFrame>& frame) {
    const std::string& path = o.frames[i];
    const int round = static_cast<int>(calls++ / o.frames.size()) + 1;
    if (!frame) {
      io.err << fmt::format("round {}: {}: no pose ({}); left out\n", round, path,
                            poseFailureText(r.estimate.failure));
      return;
    }
    io.err << fmt::format(
        "round {}: {}: pose {}, {} edge pixels, confidence {:.2f}{}\n", round, path,
        poseText(frame->start), frame->pixels.size(), r.estimate.confidence,
        r.estimate.ok ? ""
                      : std::string(" (refused: ") + poseFailureText(r.estimate.failure) + ")");
  };
  const RefineObserver observe =
      localizingObserver([&](std::size_t i) { return source.read(o.frames[i]); }, source.field(),
                         source.localizerSetup(), heard);
  const NearestLineGrid grid(source.fieldModel());
  const RefineResult r = refineCalibration(start, grid, o.frames, observe, options);
  const CalibrationComparison cmp = compareCalibrations(start, r.calibration, 10.0);
  printRefineResult(r, start, cmp, io.out);
  if (!r.degenerate.empty()) {
    io.err << "calib refine: nothing written: " << r.degenerate << "\n";
    return kExitFailure;
  }
  r.calibration.save(o.out);
  writeFileAtomically(report_path, reportJson(o, r, cmp).dump(2) + "\n");
  io.out << "wrote " << o.out << " and " << report_path << "\n";
  return kExitOk;
}

struct BootstrapCliOptions {
  std::vector<std::string> frames;
  std::string field, out, report, mask, laws, canny_thresholds, overlays, heights;
  std::string degree = "auto";
  bool force = false;
};

// "auto" (kAutoDegree) or a degree 2 .. 12; throws InputError for anything else.
int parseDegree(const std::string& text) {
  if (text == "auto") return kAutoDegree;
  const std::optional<double> d = parseNumber(text);
  if (!d || *d != std::floor(*d) || *d < 2 || *d > 12)
    throw InputError("'" + text + "': expected auto or a whole number 2 .. 12");
  return static_cast<int>(*d);
}

// "LO,HI" (metres) into the heights the bootstrap tries; throws InputError for anything else.
void parseHeights(const std::string& text, BootstrapOptions& options) {
  const std::size_t comma = text.find(',');
  const std::optional<double> lo = parseNumber(text.substr(0, comma));
  const std::optional<double> hi =
      comma == std::string::npos ? std::nullopt : parseNumber(text.substr(comma + 1));
  if (!lo || !hi || !(*lo > 0) || !(*hi > *lo) || !(*hi <= 20))
    throw InputError("'" + text + "': expected LO,HI metres, 0 < LO < HI <= 20");
  options.min_height_m = *lo;
  options.max_height_m = *hi;
}

// "hyperbolic,tangent" into the families; throws InputError for anything else.
std::vector<RadialLawFamily> parseLawList(const std::string& text) {
  std::vector<RadialLawFamily> families;
  for (const std::string& item : splitList(text)) {
    if (item.empty())
      throw InputError("'" + text + "': an empty item; expected radial laws, comma-separated");
    families.push_back(parseRadialLawFamily(item));
  }
  if (families.empty()) throw InputError("'" + text + "': expected radial laws, comma-separated");
  return families;
}

nlohmann::json candidateJson(const LawCandidate& c) {
  return {{"law", radialLawFamilyName(c.law.family)},
          {"shape", c.law.shape},
          {"scale_px", c.law.scale_px},
          {"scale_m", c.law.scale_m},
          {"alignment", c.alignment},
          {"field_score", c.field_score},
          {"posed", c.posed}};
}

// The report of `calib bootstrap`: the mirror's image, the laws tried (the best few of
// each step), the one chosen, the joint fit (RefineResult's JSON) and every frame's pose.
nlohmann::json bootstrapJson(const BootstrapCliOptions& o, const BootstrapResult& r) {
  nlohmann::json shapes = nlohmann::json::array(), scaled = nlohmann::json::array(),
                 frames = nlohmann::json::array();
  for (std::size_t k = 0; k < r.shapes.size() && k < 10; ++k)
    shapes.push_back(candidateJson(r.shapes[k]));
  for (std::size_t k = 0; k < r.scaled.size() && k < 10; ++k)
    scaled.push_back(candidateJson(r.scaled[k]));
  for (const BootstrapFrame& f : r.frames) {
    frames.push_back({{"frame", f.name},
                      {"posed", f.posed},
                      {"refused", f.refused},
                      {"x_m", f.pose.x()},
                      {"y_m", f.pose.y()},
                      {"theta_deg", f.pose.theta * kDegPerRad},
                      {"confidence", f.confidence}});
  }
  nlohmann::json report = {{"field", o.field},
                           {"out", o.out},
                           {"mirror_image",
                            {{"center_px", {r.mirror.center_px.x(), r.mirror.center_px.y()}},
                             {"rim_radius_px", r.mirror.rim_radius_px}}},
                           {"chosen", candidateJson(r.chosen)},
                           {"shapes", shapes},
                           {"scaled", scaled},
                           {"frames", frames},
                           {"refusal", r.refusal}};
  if (!r.degrees.empty()) {
    nlohmann::json degrees = nlohmann::json::array();
    for (const DegreeTrial& t : r.degrees)
      degrees.push_back({{"degree", t.degree},
                         {"mean_confidence", t.mean_confidence},
                         {"against", t.against},
                         {"gain", t.gain},
                         {"gain_se", t.gain_se},
                         {"refusal", t.refusal}});
    report["degrees"] = degrees;
  }
  if (r.refined) report["refine"] = toJson(*r.refined);
  return report;
}

int runBootstrap(const BootstrapCliOptions& o, const CliIo& io) {
  BootstrapOptions options;
  if (!o.laws.empty()) options.families = parseLawList(o.laws);
  options.mask_path = o.mask;
  options.degree = parseDegree(o.degree);
  if (!o.heights.empty()) parseHeights(o.heights, options);
  options.refine.jackknife = true;
  parseCannyThresholds(o.canny_thresholds, options.localizer.canny);
  const std::string report_path = reportPath(o.out, o.report, o.overlays);
  std::optional<OutputFolder> overlays;
  if (!o.overlays.empty()) overlays.emplace(o.overlays, FolderClaim{"calib bootstrap", o.force});
  const FieldSpec field = loadFieldSpec(o.field);
  const std::vector<cv::Mat> frames = readFrames(o.frames);
  const BootstrapResult r = bootstrapCalibration(
      frames, o.frames, field, options, [&](const std::string& s) { io.err << s << "\n"; });

  io.out << fmt::format("mirror image: center ({:.2f}, {:.2f}) px, rim {:.1f} px\n",
                        r.mirror.center_px.x(), r.mirror.center_px.y(), r.mirror.rim_radius_px);
  io.out << "radial laws by how the frames' segments align with two axes (best 5):\n";
  for (std::size_t k = 0; k < r.shapes.size() && k < 5; ++k)
    io.out << fmt::format("  {:.3f}  {}\n", r.shapes[k].alignment, r.shapes[k].law.describe());
  io.out << "at scale, by the frames' confidence on the field (best 5):\n";
  for (std::size_t k = 0; k < r.scaled.size() && k < 5; ++k)
    io.out << fmt::format("  {:6.2f} ({} of {} frames posed)  {}\n", r.scaled[k].field_score,
                          r.scaled[k].posed, o.frames.size(), r.scaled[k].law.describe());
  if (!r.degrees.empty()) {
    io.out << fmt::format(
        "the polynomial's degree: a higher one kept where its frames' confidence gains over {} "
        "standard errors:\n",
        kDegreeGainSe);
    for (const DegreeTrial& t : r.degrees) {
      io.out << fmt::format("  {:2d}: mean confidence {:.4f}", t.degree, t.mean_confidence);
      if (t.against > 0)
        io.out << fmt::format(", gain over {} {:+.4f} (standard error {:.4f})", t.against, t.gain,
                              t.gain_se);
      if (!t.refusal.empty()) io.out << ", refused: " << t.refusal;
      io.out << (r.refined && r.refined->calibration.degree() == t.degree ? "  <- kept\n" : "\n");
    }
  }
  if (r.refined) {
    printRefineResult(*r.refined, *r.start,
                      compareCalibrations(*r.start, r.refined->calibration, 10.0), io.out);
  }
  io.out << "frames at the bootstrapped calibration:\n";
  for (const BootstrapFrame& f : r.frames) {
    io.out << "  " << f.name << ": "
           << (f.posed ? poseText(f.pose) + fmt::format(", confidence {:.2f}", f.confidence)
                       : "refused (" + f.refused + ")")
           << "\n";
  }
  if (!o.overlays.empty() && r.refined) {
    // Each frame as `localize --debug-dir` draws it, localized as the bootstrap did.
    const Localizer localizer = makeLocalizer(r.refined->calibration, field, r.setup);
    const FieldModel model(field);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      writeLocalizationDebug(o.overlays, std::filesystem::path(o.frames[i]).stem().string(),
                             frames[i], localizer.localize(frames[i]), r.refined->calibration,
                             model);
    }
    overlays->keep();
    io.out << "overlays of every frame in " << o.overlays << "\n";
  }
  if (!r.refusal.empty()) {
    io.err << "calib bootstrap: nothing written: " << r.refusal << "\n";
    return kExitFailure;
  }
  r.refined->calibration.save(o.out);
  writeFileAtomically(report_path, bootstrapJson(o, r).dump(2) + "\n");
  io.out << "wrote " << o.out << " and " << report_path << "\n";
  return kExitOk;
}

}  // namespace

void addCalibBootstrapCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<BootstrapCliOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "bootstrap",
      "A calibration from frames taken on a known field at several poses alone (no "
      "calibration, no mirror spec): the mirror's image, a radial law, then calib refine's "
      "joint fit (calib/bootstrap.hpp)");
  cmd->add_option("FRAME", o->frames, "frames taken on the field at distinct poses, 3 or more")
      ->required();
  cmd->add_option("--field", o->field, "field spec JSON (the field the frames show)")->required();
  cmd->add_option("--out", o->out, "calibration file to write")->required();
  cmd->add_option("--report", o->report,
                  "report JSON to write (default: beside --out, OUT.report.json)");
  cmd->add_option("--mask", o->mask,
                  "mask PNG, 0 at the static pixels to ignore (the body, struts; `calib mask`)");
  cmd->add_option("--laws", o->laws,
                  "radial laws to try, comma-separated: hyperbolic, equiangular, tangent, cubic "
                  "(default: all)")
      ->check(checkedBy([](const std::string& v) { parseLawList(v); }, "LIST"));
  cmd->add_option("--degree", o->degree,
                  "the polynomial's degree, 2 .. 12, or auto (the default): the bootstrap at 8, "
                  "10 and 12, a higher degree kept only where the frames' confidence gains "
                  "significantly (three times the time)")
      ->check(checkedBy([](const std::string& v) { parseDegree(v); }, "DEGREE"));
  cmd->add_option("--heights", o->heights,
                  "the viewpoint's height above the floor, metres: the laws whose scale is that "
                  "height (all but the cubic) are tried between LO and HI (default 0.35,1.2: an "
                  "MSL robot is at most 0.8 m tall)")
      ->check(checkedBy(
          [](const std::string& v) {
            BootstrapOptions options;
            parseHeights(v, options);
          },
          "LO,HI"));
  cmd->add_option("--overlays", o->overlays,
                  "folder for each frame's pictures at the result, as `localize --debug-dir` "
                  "draws them (the field model through the calibration over the segments, "
                  "and a top view)");
  addForceFlag(cmd, o->force);
  addCannyThresholdsOption(cmd, o->canny_thresholds);
  cmd->callback([&action, &io, o] { action = [&io, o] { return runBootstrap(*o, io); }; });
}

void addCalibRefineCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<RefineCliOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "refine",
      "Refit a calibration's mirror center and radial polynomial, with every frame's pose, to "
      "the line edges of frames taken on a known field (no carpet, no table)");
  cmd->add_option("FRAME", o->frames, "frames taken on the field (PNG, JPEG or BMP)")->required();
  addFrameSourceOptions(cmd, o->source);
  cmd->add_option("--out", o->out, "refined calibration file to write")->required();
  cmd->add_option("--report", o->report,
                  "report JSON to write (default: beside --out, OUT.report.json)");
  cmd->add_option("--height", o->height_m,
                  "the viewpoint's height above the floor, metres: for --fit ...,tilt when the "
                  "calibration has no tilt yet")
      ->check(positiveUpTo(10));
  cmd->add_option("--fit", o->fit,
                  "what to refit, comma-separated: center, radial, tilt (the view's tilt, for "
                  "a mirror or camera mounted askew; needs --height)")
      ->check(checkedBy(
          [](const std::string& value) {
            RefineOptions unused;
            parseFitList(value, &unused);
          },
          "LIST"));
  cmd->callback([&action, &io, o] { action = [&io, o] { return runRefine(*o, io); }; });
}

}  // namespace omnipitch
