// `omnipitch calib fit`, `compare`, `import-ocam` and `mask`: calibrations and masks from
// what teams record (`calib refine`: refine_command.cpp).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <utility>

#include "commands.hpp"
#include "omnipitch/calib/calibrate.hpp"
#include "omnipitch/calib/mirror_image.hpp"
#include "omnipitch/calib/ocam.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/localizer/image_file.hpp"
#include "omnipitch/localizer/search_mask.hpp"
#include "omnipitch/report/plot.hpp"

namespace omnipitch {

std::vector<cv::Mat> readFrames(const std::vector<std::string>& paths) {
  std::vector<cv::Mat> frames;
  for (const std::string& f : paths) {
    frames.push_back(readImageFile(f, ImageColor::kBgr));
    if (frames.back().size() != frames.front().size())
      throw InputError(f + ": its size differs from " + paths.front() + "'s");
  }
  return frames;
}

namespace {

Eigen::Vector2d parsePixel(const std::string& text, const std::string& what) {
  const std::size_t comma = text.find(',');
  const std::optional<double> u = parseNumber(text.substr(0, comma));
  const std::optional<double> v =
      comma == std::string::npos ? std::nullopt : parseNumber(text.substr(comma + 1));
  if (!u || !v) throw InputError(what + " '" + text + "': expected U,V (pixels)");
  return {*u, *v};
}

// A U,V pixel option: what parsePixel refuses is a usage error.
const CLI::Validator kPixelValidator =
    checkedBy([](const std::string& value) { parsePixel(value, "pixel"); }, "U,V");

struct FitOptions {
  std::string samples, table, carpet, center, origin, out, mask, image_size, unit = "mm";
  std::vector<double> rings_m;
  int degree = kDefaultCalibrationDegree;
  double max_distance_m = kDefaultCalibrationDistanceM;
  bool fit_center = false;
};

std::string pixelText(const Eigen::Vector2d& p) {
  return fmt::format("({:.2f}, {:.2f})", p.x(), p.y());
}

int runFit(const FitOptions& o, const CliIo& io) {
  checkOutputFile(o.out, FileKind::kJson, "--out");
  CalibrationFitOptions f;
  f.source = !o.carpet.empty()  ? CalibrationSource::kCarpet
             : !o.table.empty() ? CalibrationSource::kTable
                                : CalibrationSource::kSamples;
  f.path = !o.carpet.empty() ? o.carpet : !o.table.empty() ? o.table : o.samples;
  f.rings_m = o.rings_m;
  f.center_px = parsePixel(o.center, "--center");
  f.fit_center = o.fit_center;
  if (!o.origin.empty()) f.origin_px = parsePixel(o.origin, "--table-origin");
  f.table_unit_m = o.unit == "mm" ? 0.001 : 1.0;
  f.degree = o.degree;
  f.max_distance_m = o.max_distance_m;
  f.mask_path = o.mask;
  if (!o.image_size.empty()) f.image_size_px = parseImageSize("--image-size", o.image_size);
  const CalibrationReport r = fitCalibration(f);
  const RadialCalibration& c = r.fit.calibration;
  if (!r.rings.empty()) {
    io.out << "rings found at radii (px):";
    for (const RadialSample& s : r.rings) {
      io.out << fmt::format(" {:.1f} ({:.2f} m)", s.radius_px, s.distance_m);
    }
    io.out << "\n";
  }
  if (r.center_fitted) {
    io.out << "center: fitted " << pixelText(r.center_px) << " px, "
           << pixelText(r.center_px - r.given_center_px) << " from --center";
    if (!r.converged) {
      io.out << fmt::format(" (stopped after {} steps, the last {:.4f} px)", r.center_iterations,
                            r.center_last_step_px);
    }
    io.out << "\n";
  }
  if (r.truncated_at_px) {
    io.out << fmt::format(
        "the fitted distance stops growing at {:.1f} px ({:.2f} m; the samples reach {:.1f} px): "
        "the calibration holds to there\n",
        *r.truncated_at_px, *c.distance(*r.truncated_at_px), r.samples_reach_px);
  }
  c.save(o.out);
  io.out << fmt::format(
      "wrote {}: degree {} from {} samples ({} dropped as outliers), radius {:.1f} .. {:.1f} px; "
      "rms {:.2f} cm, max {:.2f} cm\n",
      o.out, c.degree(), r.fit.samples.size(), r.samples_dropped, c.minRadiusPx(), c.maxRadiusPx(),
      100 * r.fit.rms_m, 100 * r.fit.max_abs_m);
  if (!r.rings.empty()) {
    io.out << "residual at each ring:\n";
    for (std::size_t i = 1; i < r.fit.samples.size(); ++i) {
      io.out << fmt::format("  {:5.2f} m at {:6.1f} px: {:+6.2f} cm\n", r.fit.samples[i].distance_m,
                            r.fit.samples[i].radius_px, 100 * r.fit.residual_m[i]);
    }
  }
  io.out << "max |residual| by floor distance:\n";
  for (const DistanceBandResidual& band : r.residual_by_distance) {
    io.out << fmt::format("  {:4.1f} .. {:4.1f} m: {:6.2f} cm\n", band.from_m, band.to_m,
                          100 * band.max_abs_m);
  }
  return kExitOk;
}

struct CompareOptions {
  std::string a, b;
  double step_px = 10.0;
};

int runCompare(const CompareOptions& o, const CliIo& io) {
  const RadialCalibration a = RadialCalibration::load(o.a), b = RadialCalibration::load(o.b);
  CalibrationComparison cmp;
  try {
    cmp = compareCalibrations(a, b, o.step_px);
  } catch (const InputError& e) {
    throw InputError(o.a + " and " + o.b + ": " + e.what());
  }
  io.out << fmt::format(
      "centers: A {}, B {} px: B - A = ({:+.2f}, {:+.2f}) px\nfloor distance by radius from each "
      "one's center (m):\nradius_px,a_m,b_m,b_minus_a_cm\n",
      pixelText(a.center()), pixelText(b.center()), cmp.shift_px.x(), cmp.shift_px.y());
  for (const CalibrationComparison::Row& row : cmp.rows) {
    io.out << fmt::format("{:.1f},{:.3f},{:.3f},{:+.1f}\n", row.radius_px, row.a_m, row.b_m,
                          100 * (row.b_m - row.a_m));
  }
  for (const auto& [name, c] : {std::pair{"A", &a}, std::pair{"B", &b}}) {
    if (c->tilt())
      io.out << name
             << " carries a view tilt, which this comparison of radial profiles leaves out\n";
  }
  io.out << fmt::format(
      "both hold from {:.1f} to {:.1f} px; the largest difference: {:+.1f} cm at {:.1f} px (A "
      "{:.2f} m)\n",
      cmp.from_px, cmp.to_px, 100 * (cmp.largest.b_m - cmp.largest.a_m), cmp.largest.radius_px,
      cmp.largest.a_m);
  return kExitOk;
}

struct OcamOptions {
  std::string file, out;
  double height_m = 0, max_distance_m = kDefaultCalibrationDistanceM;
  int degree = kDefaultCalibrationDegree;
};

int runImportOcam(const OcamOptions& o, const CliIo& io) {
  checkOutputFile(o.out, FileKind::kJson, "--out");
  const OcamModel model = readOcamModel(o.file);
  const CalibrationFit fit = ocamCalibration(model, o.height_m, o.degree, o.max_distance_m);
  const Eigen::Vector2d center = model.centerPx();
  fit.calibration.save(o.out);
  io.out << fmt::format(
      "wrote {}: center ({:.2f}, {:.2f}) px, {}x{}, degree {}, radius 0 .. {:.1f} px ({:.2f} m); "
      "rms {:.2f} cm, max {:.2f} cm against the toolbox's model\n",
      o.out, center.x(), center.y(), model.width, model.height, o.degree,
      fit.calibration.maxRadiusPx(), *fit.calibration.distance(fit.calibration.maxRadiusPx()),
      100 * fit.rms_m, 100 * fit.max_abs_m);
  return kExitOk;
}

struct MaskOptions {
  std::vector<std::string> frames;
  std::string center, out;
  double radius_px = 0;
  int dark_below = 50, grow_px = 3;
  bool no_static_edges = false;
};

int runMask(const MaskOptions& o, const CliIo& io) {
  checkOutputFile(o.out, FileKind::kPng, "--out");
  const std::vector<cv::Mat> frames = readFrames(o.frames);
  const StaticMask m = staticMask(frames, parsePixel(o.center, "--center"), o.radius_px,
                                  o.dark_below, o.grow_px, !o.no_static_edges);
  writePng(o.out, m.mask);
  io.out << "wrote " << o.out << ": " << cv::countNonZero(m.mask) << " of " << m.mask.total()
         << " pixels searched; left out: " << m.dark_px << " dark in every frame, ";
  if (m.edges_used)
    io.out << m.edge_px << " more on an edge in every frame";
  else
    io.out << "no edge rule ("
           << (o.no_static_edges ? "--no-static-edges" : "it needs 3 frames or more") << ")";
  io.out << ", then what lies beyond the radius, grown by " << o.grow_px << " px\n";
  return kExitOk;
}

struct RimOptions {
  std::vector<std::string> frames;
  std::string json;
};

int runRim(const RimOptions& o, const CliIo& io) {
  if (!o.json.empty()) checkOutputFile(o.json, FileKind::kJson, "--json");
  const MirrorImage m = findMirrorImage(readFrames(o.frames));
  io.out << fmt::format(
      "mirror image: center ({:.2f}, {:.2f}) px, rim radius {:.2f} px; {} of {} rays on the rim "
      "(rms {:.2f} px); live above a grey range of {:.0f}\n",
      m.center_px.x(), m.center_px.y(), m.rim_radius_px, m.rays_on_rim, m.rays, m.rms_px,
      m.live_threshold);
  if (!o.json.empty()) {
    const nlohmann::json j = {{"center_px", {m.center_px.x(), m.center_px.y()}},
                              {"rim_radius_px", m.rim_radius_px},
                              {"rays", m.rays},
                              {"rays_on_rim", m.rays_on_rim},
                              {"rms_px", m.rms_px},
                              {"frames", o.frames}};
    writeFileAtomically(o.json, j.dump(2) + "\n");
    io.out << "wrote " << o.json << "\n";
  }
  return kExitOk;
}

// fit
void addFitCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "fit",
      "Fit the radial polynomial calibration to (radius, distance) samples or a "
      "per-pixel distance table");
  CLI::Option_group* source = cmd->add_option_group("source", "what the fit reads: exactly one of");
  CLI::Option* samples =
      source->add_option("--samples", o->samples, "CSV with header radius_px,distance_m");
  source->add_option("--table", o->table,
                     "per-pixel floor distances: rows of numbers, inf outside the mirror");
  CLI::Option* carpet =
      source->add_option("--carpet", o->carpet,
                         "a calibration-carpet image (grey, concentric rings at known distances)");
  source->require_option(1);
  CLI::Option* rings =
      cmd->add_option("--rings", o->rings_m, "the carpet's ring distances, metres, increasing")
          ->delimiter(',');
  carpet->needs(rings);
  cmd->add_option("--center", o->center,
                  "the mirror center in the image: U,V pixels (with --fit-center: the guess)")
      ->required()
      ->check(kPixelValidator);
  cmd->add_flag("--fit-center", o->fit_center,
                "fit the center with the polynomial (robustly): the point about which the "
                "table's distances or the carpet's rings are concentric; it needs pixels "
                "(--table or --carpet)")
      ->excludes(samples);
  cmd->add_option("--table-origin", o->origin,
                  "image pixel of the table's first number or the carpet image's corner: "
                  "U,V (default: centered on --center)")
      ->check(kPixelValidator);
  cmd->add_option("--unit", o->unit, "the table's unit: mm or m")
      ->check(CLI::IsMember({"mm", "m"}));
  cmd->add_option("--degree", o->degree, "polynomial degree")->check(CLI::Range(1, 20));
  cmd->add_option("--max-distance", o->max_distance_m, "fit floor distances up to this, metres")
      ->check(positiveUpTo(100));
  cmd->add_option("--mask", o->mask,
                  "a search mask PNG (`calib mask`) the calibration carries: localize and eval "
                  "use it with the calibration (kept as a path relative to --out)");
  cmd->add_option("--image-size", o->image_size,
                  "WIDTHxHEIGHT: the frames the calibration is for (localize and track then "
                  "refuse frames of another size)")
      ->check(checkedBy([](const std::string& v) { parseImageSize("--image-size", v); }, "WxH"));
  cmd->add_option("--out", o->out, "calibration file to write")->required();
  cmd->callback([&action, &io, o] { action = [&io, o] { return runFit(*o, io); }; });
}

// compare
void addCompareCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "compare", "Floor distances of two calibrations side by side, radius by radius");
  cmd->add_option("A", o->a, "a calibration file")->required();
  cmd->add_option("B", o->b, "another calibration file")->required();
  cmd->add_option("--step", o->step_px, "radius step, pixels")->check(finiteIn(0.01, 100));
  cmd->callback([&action, &io, o] { action = [&io, o] { return runCompare(*o, io); }; });
}

// import-ocam
void addImportOcamCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<OcamOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "import-ocam", "Turn an OCamCalib calib_results.txt into the radial calibration");
  cmd->add_option("FILE", o->file, "calib_results.txt of Scaramuzza's OCamCalib toolbox")
      ->required();
  cmd->add_option("--height", o->height_m, "the mirror viewpoint's height above the floor, m")
      ->required()
      ->check(positiveUpTo(10));
  cmd->add_option("--degree", o->degree, "polynomial degree")->check(CLI::Range(1, 20));
  cmd->add_option("--max-distance", o->max_distance_m, "fit floor distances up to this, metres")
      ->check(positiveUpTo(100));
  cmd->add_option("--out", o->out, "calibration file to write")->required();
  cmd->callback([&action, &io, o] { action = [&io, o] { return runImportOcam(*o, io); }; });
}

// mask
void addMaskCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<MaskOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "mask",
      "Derive a search mask from frames of a moving robot: pixels dark in all of them, "
      "edges found in all of them (body, struts) and outside the mirror are left out");
  cmd->add_option("FRAME", o->frames, "recorded frames (PNG, JPEG or BMP), a few")->required();
  cmd->add_option("--center", o->center, "the mirror center: U,V pixels")
      ->required()
      ->check(kPixelValidator);
  cmd->add_option("--radius", o->radius_px, "the mirror's useful radius, pixels")
      ->required()
      ->check(positiveUpTo(1e5));
  cmd->add_option("--dark-below", o->dark_below, "grey level under which a pixel is dark")
      ->check(CLI::Range(1, 255));
  cmd->add_flag("--no-static-edges", o->no_static_edges,
                "do not leave out the edges found in every frame (the rule runs with 3 "
                "frames or more: the outlines of a body or struts that are not dark)");
  cmd->add_option("--grow", o->grow_px, "grow the left-out areas by this many pixels")
      ->check(CLI::Range(0, 50));
  cmd->add_option("--out", o->out, "mask PNG to write (255: searched)")->required();
  cmd->callback([&action, &io, o] { action = [&io, o] { return runMask(*o, io); }; });
}

// rim
void addRimCommand(CLI::App* calib, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<RimOptions>();
  CLI::App* cmd = calib->add_subcommand(
      "rim",
      "Find the mirror's image in frames of a moving robot, with no calibration: the circle "
      "inside which the frames differ (calib/mirror_image.hpp); its center and radius are "
      "what --center and --radius of `calib fit` and `calib mask` ask for");
  cmd->add_option("FRAME", o->frames,
                  "recorded frames (PNG, JPEG or BMP) at different poses, 2 or more")
      ->required();
  cmd->add_option("--json", o->json, "also write the result to this JSON file");
  cmd->callback([&action, &io, o] { action = [&io, o] { return runRim(*o, io); }; });
}

}  // namespace

void addCalibCommands(CLI::App& app, const CliIo& io, CliAction& action) {
  CLI::App* calib = app.add_subcommand("calib", "Calibrations and masks from recorded data");
  calib->require_subcommand(1);
  addFitCommand(calib, io, action);
  addCompareCommand(calib, io, action);
  addImportOcamCommand(calib, io, action);
  addMaskCommand(calib, io, action);
  addRimCommand(calib, io, action);
  addCalibRefineCommand(calib, io, action);
  addCalibBootstrapCommand(calib, io, action);
}

}  // namespace omnipitch
