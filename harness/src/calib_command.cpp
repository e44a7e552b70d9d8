// `omnipitch calib fit` and `omnipitch calib mask`: calibrations and masks from what
// teams record.

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "omnipitch/harness/calibration_sources.hpp"
#include "omnipitch/harness/cli.hpp"
#include "omnipitch/harness/plot.hpp"

namespace omnipitch {
namespace {

Eigen::Vector2d parsePixel(const std::string& text, const std::string& what) {
  std::istringstream s(text);
  double u = 0, v = 0;
  char comma = 0;
  if (!(s >> u >> comma >> v) || comma != ',' || !s.eof())
    throw std::invalid_argument(what + " '" + text + "': expected U,V (pixels)");
  return {u, v};
}

struct FitOptions {
  std::string samples, table, carpet, center, origin, out, mask, unit = "mm";
  std::vector<double> rings_m;
  int degree = 8;
  double max_distance_m = 10.0;
  bool fit_center = false;
};

std::string pixelText(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

int runFit(const FitOptions& o, const CliIo& io) {
  if (o.samples.empty() + o.table.empty() + o.carpet.empty() != 2)
    throw std::invalid_argument("give exactly one of --samples, --table and --carpet");
  const Eigen::Vector2d given_center = parsePixel(o.center, "--center");
  Eigen::Vector2d center = given_center;
  std::vector<RadialSample> samples;
  bool robust = true;
  if (!o.carpet.empty()) {
    if (o.rings_m.empty()) throw std::invalid_argument("--carpet needs --rings");
    const cv::Mat grey = cv::imread(o.carpet, cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw std::runtime_error(o.carpet + ": cannot read the image");
    // The carpet image is a crop around the mirror center unless its origin is given.
    const Eigen::Vector2d origin =
        o.origin.empty() ? Eigen::Vector2d(center - Eigen::Vector2d(grey.cols / 2, grey.rows / 2))
                         : parsePixel(o.origin, "--table-origin");
    Eigen::Vector2d in_carpet = center - origin;
    // The rings are traced along rays from the center, so a moved center is traced again.
    for (int pass = 0; o.fit_center && pass < 3; ++pass) {
      const std::vector<PixelSample> points =
          ringPointsFromCarpet(grey, in_carpet, o.rings_m, o.carpet);
      in_carpet = fitRadialCalibrationAndCenter(points, o.degree, in_carpet).calibration.center();
    }
    center = in_carpet + origin;
    samples = ringsFromCarpet(grey, in_carpet, o.rings_m, o.carpet);
    robust = false;  // a handful of exact samples: none to spare
    io.out << "rings found at radii (px):";
    for (std::size_t i = 1; i < samples.size(); ++i) {
      char buf[48];
      std::snprintf(buf, sizeof buf, " %.1f (%.2f m)", samples[i].radius_px, samples[i].distance_m);
      io.out << buf;
    }
    io.out << "\n";
  } else if (!o.samples.empty()) {
    if (o.fit_center)
      throw std::invalid_argument("--fit-center needs pixels: --table or --carpet, not --samples");
    for (const RadialSample& s : readRadialSamplesCsv(o.samples)) {
      if (s.distance_m <= o.max_distance_m) samples.push_back(s);
    }
  } else {
    const double unit = o.unit == "mm" ? 0.001 : 1.0;
    const std::vector<PixelSample> pixels = readDistanceTablePixels(
        o.table,
        o.origin.empty() ? std::nullopt : std::optional(parsePixel(o.origin, "--table-origin")),
        center, unit, o.max_distance_m);
    if (o.fit_center)
      center = fitRadialCalibrationAndCenter(pixels, o.degree, center).calibration.center();
    samples = radialSamples(pixels, center);
  }
  if (o.fit_center) {
    io.out << "center: fitted " << pixelText(center) << " px, " << pixelText(center - given_center)
           << " from --center\n";
  }
  // Tables hold stray values (a jump between neighbours, a pixel of another model): fit,
  // drop the samples more than 3 robust sigmas (and 5 cm) off, fit again.
  CalibrationFit fit = fitRadialCalibration(samples, o.degree, center);
  const std::size_t all = samples.size();
  for (int pass = 0; robust && pass < 3; ++pass) {
    std::vector<double> abs_res;
    for (const double r : fit.residual_m) abs_res.push_back(std::abs(r));
    std::nth_element(abs_res.begin(), abs_res.begin() + abs_res.size() / 2, abs_res.end());
    const double limit = std::max(0.05, 3.0 * 1.4826 * abs_res[abs_res.size() / 2]);
    std::vector<RadialSample> kept;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (std::abs(fit.residual_m[i]) <= limit) kept.push_back(samples[i]);
    }
    if (kept.size() == samples.size()) break;
    samples = std::move(kept);
    fit = fitRadialCalibration(samples, o.degree, center);
  }
  // The calibration holds from the innermost measured radius out. Inside a carpet's first
  // ring nothing was measured (the center sample only anchors the polynomial): it is held
  // a quarter of the ring spacing inside the first ring (a 1 m center circle seen from
  // its center has its inner edge there), no farther.
  double innermost = fit.calibration.maxRadiusPx();
  for (std::size_t i = o.carpet.empty() ? 0 : 1; i < samples.size(); ++i)
    innermost = std::min(innermost, samples[i].radius_px);
  if (!o.carpet.empty() && samples.size() > 2)
    innermost -= 0.25 * (samples[2].radius_px - samples[1].radius_px);
  if (innermost < fit.calibration.maxRadiusPx()) fit.calibration.setMinRadiusPx(innermost);
  // A floor distance must grow with the radius; a polynomial may turn near the end of its
  // samples: it is held only to where it still grows.
  if (const std::optional<double> fall = fit.calibration.firstFallPx()) {
    const double reach_before = fit.calibration.maxRadiusPx();
    if (*fall <= fit.calibration.minRadiusPx())
      throw std::runtime_error(
          "the fitted floor distance does not grow with the radius: lower --degree");
    fit.calibration = fit.calibration.truncated(*fall);
    char note[200];
    std::snprintf(note, sizeof note,
                  "the fitted distance stops growing at %.1f px (%.2f m; the samples reach %.1f "
                  "px): the calibration holds to there\n",
                  *fall, *fit.calibration.distance(*fall), reach_before);
    io.out << note;
  }
  if (!o.mask.empty()) {
    if (cv::imread(o.mask, cv::IMREAD_GRAYSCALE).empty())
      throw std::runtime_error(o.mask + ": cannot read the mask (a PNG expected)");
    fit.calibration.setMaskPath(o.mask);
  }
  fit.calibration.save(o.out);
  char line[160];
  std::snprintf(line, sizeof line,
                "wrote %s: degree %d from %zu samples (%zu dropped as outliers), radius %.1f .. "
                "%.1f px; rms %.2f cm, max %.2f cm\n",
                o.out.c_str(), o.degree, samples.size(), all - samples.size(),
                fit.calibration.minRadiusPx(), fit.calibration.maxRadiusPx(), 100 * fit.rms_m,
                100 * fit.max_abs_m);
  io.out << line;
  if (!o.carpet.empty()) {
    io.out << "residual at each ring:\n";
    for (std::size_t i = 1; i < fit.samples.size(); ++i) {
      std::snprintf(line, sizeof line, "  %5.2f m at %6.1f px: %+6.2f cm\n",
                    fit.samples[i].distance_m, fit.samples[i].radius_px, 100 * fit.residual_m[i]);
      io.out << line;
    }
  }
  io.out << "max |residual| by floor distance:\n";
  for (const auto& [from, to] : {std::pair{0.0, 1.0},
                                 {1.0, 2.0},
                                 {2.0, 3.0},
                                 {3.0, 4.0},
                                 {4.0, 6.0},
                                 {6.0, 8.0},
                                 {8.0, 10.0},
                                 {10.0, 15.0}}) {
    const std::optional<double> r = fit.maxAbsResidual(from, to);
    if (!r) continue;
    std::snprintf(line, sizeof line, "  %4.1f .. %4.1f m: %6.2f cm\n", from, to, 100 * *r);
    io.out << line;
  }
  return kExitOk;
}

struct CompareOptions {
  std::string a, b;
  double step_px = 10.0;
};

int runCompare(const CompareOptions& o, const CliIo& io) {
  const RadialCalibration a = RadialCalibration::load(o.a), b = RadialCalibration::load(o.b);
  const Eigen::Vector2d shift = b.center() - a.center();
  char line[200];
  std::snprintf(line, sizeof line,
                "centers: A %s, B %s px: B - A = (%+.2f, %+.2f) px\n"
                "floor distance by radius from each one's center (m):\n"
                "radius_px,a_m,b_m,b_minus_a_cm\n",
                pixelText(a.center()).c_str(), pixelText(b.center()).c_str(), shift.x(), shift.y());
  io.out << line;
  const double from = std::max(a.minRadiusPx(), b.minRadiusPx()),
               reach = std::min(a.maxRadiusPx(), b.maxRadiusPx());
  if (!(from < reach))
    throw std::runtime_error(o.a + " and " + o.b + ": their radius ranges do not overlap");
  double worst = 0.0, worst_at = from;
  std::vector<double> radii;
  for (double r = std::max(o.step_px, std::ceil(from / o.step_px) * o.step_px); r < reach;
       r += o.step_px)
    radii.push_back(r);
  radii.push_back(reach);  // the common reach itself, where calibrations part most
  for (const double r : radii) {
    const double da = *a.distance(r), db = *b.distance(r);
    std::snprintf(line, sizeof line, "%.1f,%.3f,%.3f,%+.1f\n", r, da, db, 100 * (db - da));
    io.out << line;
    if (std::abs(db - da) > std::abs(worst)) {
      worst = db - da;
      worst_at = r;
    }
  }
  std::snprintf(line, sizeof line,
                "both hold from %.1f to %.1f px; the largest difference: %+.1f cm at %.1f px "
                "(A %.2f m)\n",
                from, reach, 100 * worst, worst_at, *a.distance(worst_at));
  io.out << line;
  return kExitOk;
}

struct OcamOptions {
  std::string file, out;
  double height_m = 0, max_distance_m = 10.0;
  int degree = 8;
};

int runImportOcam(const OcamOptions& o, const CliIo& io) {
  const OcamModel model = readOcamModel(o.file);
  const std::vector<RadialSample> samples = ocamRadialSamples(model, o.height_m, o.max_distance_m);
  const Eigen::Vector2d center(model.yc, model.xc);
  const CalibrationFit fit = fitRadialCalibration(samples, o.degree, center);
  fit.calibration.save(o.out);
  char line[200];
  std::snprintf(line, sizeof line,
                "wrote %s: center (%.2f, %.2f) px, %dx%d, degree %d, radius 0 .. %.1f px (%.2f m); "
                "rms %.2f cm, max %.2f cm against the toolbox's model\n",
                o.out.c_str(), center.x(), center.y(), model.width, model.height, o.degree,
                fit.calibration.maxRadiusPx(),
                *fit.calibration.distance(fit.calibration.maxRadiusPx()), 100 * fit.rms_m,
                100 * fit.max_abs_m);
  io.out << line;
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
  std::vector<cv::Mat> frames;
  for (const std::string& f : o.frames) {
    frames.push_back(cv::imread(f, cv::IMREAD_COLOR));
    if (frames.back().empty()) throw std::runtime_error(f + ": cannot read the image");
    if (frames.back().size() != frames.front().size())
      throw std::runtime_error(f + ": its size differs from " + o.frames.front() + "'s");
  }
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

}  // namespace

void addCalibCommands(CLI::App& app, const CliIo& io, CliAction& action) {
  CLI::App* calib = app.add_subcommand("calib", "Calibrations and masks from recorded data");
  calib->require_subcommand(1);
  {
    auto o = std::make_shared<FitOptions>();
    CLI::App* cmd = calib->add_subcommand(
        "fit",
        "Fit the radial polynomial calibration to (radius, distance) samples or a "
        "per-pixel distance table");
    cmd->add_option("--samples", o->samples, "CSV with header radius_px,distance_m");
    cmd->add_option("--table", o->table,
                    "per-pixel floor distances: rows of numbers, inf outside the mirror");
    cmd->add_option("--carpet", o->carpet,
                    "a calibration-carpet image (grey, concentric rings at known distances)");
    cmd->add_option("--rings", o->rings_m, "the carpet's ring distances, metres, increasing")
        ->delimiter(',');
    cmd->add_option("--center", o->center,
                    "the mirror center in the image: U,V pixels (with --fit-center: the guess)")
        ->required();
    cmd->add_flag("--fit-center", o->fit_center,
                  "fit the center with the polynomial (robustly): the point about which the "
                  "table's distances or the carpet's rings are concentric");
    cmd->add_option("--table-origin", o->origin,
                    "image pixel of the table's first number or the carpet image's corner: "
                    "U,V (default: centered on --center)");
    cmd->add_option("--unit", o->unit, "the table's unit: mm or m")
        ->check(CLI::IsMember({"mm", "m"}));
    cmd->add_option("--degree", o->degree, "polynomial degree")->check(CLI::Range(1, 20));
    cmd->add_option("--max-distance", o->max_distance_m, "fit floor distances up to this, metres")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--mask", o->mask,
                    "a search mask PNG (`calib mask`) the calibration carries: localize and eval "
                    "use it with the calibration (kept as a path relative to --out)");
    cmd->add_option("--out", o->out, "calibration file to write")->required();
    cmd->callback([&action, &io, o] { action = [&io, o] { return runFit(*o, io); }; });
  }
  {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* cmd = calib->add_subcommand(
        "compare", "Floor distances of two calibrations side by side, radius by radius");
    cmd->add_option("A", o->a, "a calibration file")->required();
    cmd->add_option("B", o->b, "another calibration file")->required();
    cmd->add_option("--step", o->step_px, "radius step, pixels")->check(CLI::PositiveNumber);
    cmd->callback([&action, &io, o] { action = [&io, o] { return runCompare(*o, io); }; });
  }
  {
    auto o = std::make_shared<OcamOptions>();
    CLI::App* cmd = calib->add_subcommand(
        "import-ocam", "Turn an OCamCalib calib_results.txt into the radial calibration");
    cmd->add_option("FILE", o->file, "calib_results.txt of Scaramuzza's OCamCalib toolbox")
        ->required();
    cmd->add_option("--height", o->height_m, "the mirror viewpoint's height above the floor, m")
        ->required()
        ->check(CLI::PositiveNumber);
    cmd->add_option("--degree", o->degree, "polynomial degree")->check(CLI::Range(1, 20));
    cmd->add_option("--max-distance", o->max_distance_m, "fit floor distances up to this, metres")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--out", o->out, "calibration file to write")->required();
    cmd->callback([&action, &io, o] { action = [&io, o] { return runImportOcam(*o, io); }; });
  }
  {
    auto o = std::make_shared<MaskOptions>();
    CLI::App* cmd = calib->add_subcommand(
        "mask",
        "Derive a search mask from frames of a moving robot: pixels dark in all of them, "
        "edges found in all of them (body, struts) and outside the mirror are left out");
    cmd->add_option("FRAME", o->frames, "recorded frames (PNG or JPEG), a few")->required();
    cmd->add_option("--center", o->center, "the mirror center: U,V pixels")->required();
    cmd->add_option("--radius", o->radius_px, "the mirror's useful radius, pixels")
        ->required()
        ->check(CLI::PositiveNumber);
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
}

}  // namespace omnipitch
