#include "omnipitch/harness/sweep.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/version.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/harness/mirror_info.hpp"
#include "omnipitch/harness/plot.hpp"
#include "omnipitch/harness/table.hpp"
#include "omnipitch/sim/gl_context.hpp"

namespace omnipitch {
namespace {

namespace fs = std::filesystem;

// A localizer option a sweep may set, and read back (the base value sweep.json records).
struct LocalizerKnob {
  std::function<double(const LocalizerOptions&)> get;
  std::function<void(LocalizerOptions&, double)> set;
  bool flag = false;  // an on/off option: recorded as true or false
};

// The option `field` of the stage `stage` (or of the options themselves); whole numbers are
// rounded, flags are set by any value but 0.
template <typename T>
LocalizerKnob knob(T LocalizerOptions::*field) {
  return {[field](const LocalizerOptions& o) { return static_cast<double>(o.*field); },
          [field](LocalizerOptions& o, double v) {
            if constexpr (std::is_same_v<T, bool>) {
              o.*field = v != 0.0;
            } else if constexpr (std::is_integral_v<T>) {
              o.*field = static_cast<T>(std::lround(v));
            } else {
              o.*field = v;
            }
          },
          std::is_same_v<T, bool>};
}
template <typename Stage, typename T>
LocalizerKnob knob(Stage LocalizerOptions::*stage, T Stage::*field) {
  return {
      [stage, field](const LocalizerOptions& o) { return static_cast<double>(o.*stage.*field); },
      [stage, field](LocalizerOptions& o, double v) {
        if constexpr (std::is_integral_v<T>) {
          o.*stage.*field = static_cast<T>(std::lround(v));
        } else {
          o.*stage.*field = v;
        }
      }};
}

const std::map<std::string, LocalizerKnob>& localizerKnobs() {
  using L = LocalizerOptions;
  static const std::map<std::string, LocalizerKnob> knobs = {
      {"canny.blur_sigma_px", knob(&L::canny, &CannyOptions::blur_sigma_px)},
      {"canny.low_threshold", knob(&L::canny, &CannyOptions::low_threshold)},
      {"canny.high_threshold", knob(&L::canny, &CannyOptions::high_threshold)},
      {"segments.max_deviation_px", knob(&L::segments, &LineSegmentOptions::max_deviation_px)},
      {"segments.min_length_px", knob(&L::segments, &LineSegmentOptions::min_length_px)},
      {"hough.max_range_m", knob(&L::hough, &HoughFilterOptions::max_range_m)},
      {"hough.min_length_m", knob(&L::hough, &HoughFilterOptions::min_length_m)},
      {"hough.max_length_m", knob(&L::hough, &HoughFilterOptions::max_length_m)},
      {"hough.min_line_distance_m", knob(&L::hough, &HoughFilterOptions::min_line_distance_m)},
      {"circle.radius_tolerance_m", knob(&L::circle, &CenterCircleOptions::radius_tolerance_m)},
      {"circle.vote_radius_m", knob(&L::circle, &CenterCircleOptions::vote_radius_m)},
      {"circle.min_votes", knob(&L::circle, &CenterCircleOptions::min_votes)},
      {"fit.inlier_base_m", knob(&L::fit, &ModelFitOptions::inlier_base_m)},
      {"fit.inlier_per_m", knob(&L::fit, &ModelFitOptions::inlier_per_m)},
      {"fit.iterations", knob(&L::fit, &ModelFitOptions::iterations)},
      {"min_inlier_fraction", knob(&L::min_inlier_fraction)},
      {"min_line_support", knob(&L::min_line_support)},
      {"model_fit", knob(&L::model_fit)},
      {"near_lines", knob(&L::near_lines)},
  };
  return knobs;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Sets the numeric field at dotted `path` (object keys, array indices) of `j`.
void setNumeric(nlohmann::json& j, const std::string& path, double value, const std::string& what) {
  nlohmann::json* node = &j;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else if (node->is_array() && !part.empty() &&
               part.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(part) < node->size()) {
      node = &(*node)[std::stoul(part)];
    } else {
      throw std::invalid_argument(what + ": no field '" + part + "' there");
    }
  }
  if (!node->is_number()) throw std::invalid_argument(what + ": not a number in the file");
  if (node->is_number_integer()) {
    *node = static_cast<std::int64_t>(std::lround(value));
  } else {
    *node = value;
  }
}

// The image scaled to `width`: the same optics on a sensor of another resolution.
void scaleImage(nlohmann::json& mirror, double width) {
  const double s = width / mirror["width"].get<double>();
  mirror["width"] = static_cast<int>(std::lround(width));
  mirror["height"] = static_cast<int>(std::lround(mirror["height"].get<double>() * s));
  mirror["focal_px"] = mirror["focal_px"].get<double>() * s;
  // Pixel centers at integers: the image's middle (w - 1) / 2 scales as (c + 0.5) s - 0.5.
  mirror["cx"] = (mirror["cx"].get<double>() + 0.5) * s - 0.5;
  mirror["cy"] = (mirror["cy"].get<double>() + 0.5) * s - 0.5;
  for (const char* k : {"principal_offset_u_px", "principal_offset_v_px"}) {
    if (mirror.contains(k)) mirror[k] = mirror[k].get<double>() * s;
  }
}

// The field's markings `s` times their size: a field spec that does not match the field.
// The paint (line width, marks), the goals and the run-off border keep theirs.
void scaleField(nlohmann::json& field, double s) {
  for (const char* k : {"length_m", "width_m", "center_circle_radius_m", "corner_arc_radius_m",
                        "penalty_mark_distance_m"})
    field[k] = field[k].get<double>() * s;
  for (const char* area : {"penalty_area", "goal_area"}) {
    for (const char* k : {"width_m", "depth_m"}) field[area][k] = field[area][k].get<double>() * s;
  }
  if (field.contains("penalty_arc")) {
    for (const char* k : {"radius_m", "center_from_goal_line_m"})
      field["penalty_arc"][k] = field["penalty_arc"][k].get<double>() * s;
  }
  if (field.contains("markings")) {
    for (auto& m : field["markings"]) {
      for (const char* end : {"from", "to"}) {
        for (auto& v : m[end]) v = v.get<double>() * s;
      }
    }
  }
}

std::string number(double v) { return fmt::format("{:.6g}", v); }

std::vector<std::string> paramNames(const nlohmann::json& definition) {
  std::vector<std::string> names;
  for (const auto& p : definition["params"]) names.push_back(p["path"].get<std::string>());
  return names;
}

double valueOf(const SweepPointResult& p, const SweepColumn& c) {
  if (const auto* i = std::get_if<int SweepPointResult::*>(&c.field)) return p.**i;
  return p.*std::get<double SweepPointResult::*>(c.field);
}

// sweep.csv's table: the index, the parameters' values, the figures.
Table<SweepPointResult> csvTable(const nlohmann::json& definition) {
  using P = SweepPointResult;
  std::vector<Column<P>> columns = {{"index", [](const P& p) { return Cell::whole(p.index); }}};
  const std::vector<std::string> names = paramNames(definition);
  for (std::size_t i = 0; i < names.size(); ++i) {
    columns.push_back({names[i], [i](const P& p) { return Cell::text(number(p.values.at(i))); }});
  }
  for (const SweepColumn& c : sweepColumns())
    columns.push_back({c.name, [&c](const P& p) { return Cell(valueOf(p, c), c.decimals); }});
  return Table<P>(std::move(columns));
}

// "a / b" scaled, or "–" where there is none.
std::string pair(double a, double b, double scale, int decimals) {
  return std::isfinite(a)
             ? fmt::format("{:.{}f} / {:.{}f}", a * scale, decimals, b * scale, decimals)
             : std::string("–");
}

std::string orDash(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("–");
}

std::string markdownText(const nlohmann::json& definition,
                         const std::vector<SweepPointResult>& points) {
  std::ostringstream m;
  m << "# Sweep of `" << definition["scene"].get<std::string>() << "`\n\n"
    << definition["frames"].get<int>()
    << " frames per point, evenly spread over the trajectory. The renderer sees the swept "
       "mirror; the localizer a calibration fitted to the mirror it assumes. Success: a pose "
       "within the harness's thresholds; errors folded over the center symmetry, over the "
       "frames with a pose.\n\n|";
  for (const std::string& n : paramNames(definition)) m << " " << n << " |";
  m << " success | with a pose | position median / p95 / worst (cm) | heading median / p95 (°) "
       "| calibration max error (cm) | xi | radial cm/px at 2 / 4 / 8 m |\n|";
  for (std::size_t i = 0; i < definition["params"].size() + 7; ++i) m << "---|";
  m << "\n";
  for (const SweepPointResult& p : points) {
    m << "|";
    for (const double v : p.values) m << " " << number(v) << " |";
    m << " " << (std::isfinite(p.success_rate) ? orDash(100 * p.success_rate, 1) + " %" : "–")
      << " | " << (std::isfinite(p.with_pose_rate) ? orDash(100 * p.with_pose_rate, 1) + " %" : "–")
      << " | " << pair(p.position_median_m, p.position_p95_m, 100, 1) << " / "
      << orDash(100 * p.position_max_m, 1) << " | "
      << pair(p.heading_median_deg, p.heading_p95_deg, 1, 2) << " | "
      << orDash(100 * p.calibration_max_error_m, 2) << " | " << orDash(p.xi, 3) << " | "
      << orDash(p.radial_cm_per_px_at_2m, 1) << " / " << orDash(p.radial_cm_per_px_at_4m, 1)
      << " / " << orDash(p.radial_cm_per_px_at_8m, 1) << " |\n";
  }
  m << "\n![sweep](sweep.png)\n";
  return m.str();
}

// The indices of the sweep's points that belong to the folder's shard.
std::vector<int> shardIndices(const nlohmann::json& definition) {
  const int index = definition["shard"]["index"].get<int>();
  const int count = definition["shard"]["count"].get<int>();
  std::vector<int> mine;
  for (int i = index; i < definition["points"].get<int>(); i += count) mine.push_back(i);
  return mine;
}

// "3, 7, 11" (at most ten, then how many more).
std::string indexList(const std::vector<int>& indices) {
  std::string text;
  for (std::size_t i = 0; i < indices.size() && i < 10; ++i)
    text += (i ? ", " : "") + std::to_string(indices[i]);
  if (indices.size() > 10) text += fmt::format(" and {} more", indices.size() - 10);
  return text;
}

// sweep.md's sections on the points that failed and on those the shard has not run yet.
std::string incompleteText(const nlohmann::json& definition,
                           const std::vector<SweepPointResult>& points) {
  std::ostringstream m;
  std::set<int> there;
  bool failed = false;
  for (const SweepPointResult& p : points) {
    there.insert(p.index);
    if (p.error.empty()) continue;
    if (!failed) m << "\n## Failed points\n\n";
    failed = true;
    m << "- point " << p.index << " (";
    for (std::size_t i = 0; i < p.values.size(); ++i) m << (i ? ", " : "") << number(p.values[i]);
    m << "): " << p.error << "\n";
  }
  std::vector<int> missing;
  for (const int i : shardIndices(definition)) {
    if (there.count(i) == 0) missing.push_back(i);
  }
  if (!missing.empty())
    m << "\n## Not run yet\n\n"
      << missing.size() << " point" << (missing.size() == 1 ? "" : "s") << ": "
      << indexList(missing) << "\n";
  return m.str();
}

// One parameter: errors and success against it.
void lineChart(const nlohmann::json& definition, const std::vector<SweepPointResult>& points,
               const std::string& path) {
  const std::string x = paramNames(definition).front();
  PlotSeries pm{"position median", {}, plot_colors::kBlue, PlotSeries::Style::kLine, 2};
  PlotSeries pp{"position p95", {}, plot_colors::kOrange, PlotSeries::Style::kLine, 2};
  PlotSeries hm{"heading median", {}, plot_colors::kBlue, PlotSeries::Style::kLine, 2};
  PlotSeries hp{"heading p95", {}, plot_colors::kOrange, PlotSeries::Style::kLine, 2};
  PlotSeries sr{"success, all frames", {}, plot_colors::kGreen, PlotSeries::Style::kLine, 2};
  PlotSeries sv{
      "success, circle >= 70 % visible", {}, plot_colors::kPurple, PlotSeries::Style::kLine, 2};
  for (const SweepPointResult& p : points) {
    const double v = p.values.at(0);
    pm.points.emplace_back(v, 100 * p.position_median_m);
    pp.points.emplace_back(v, 100 * p.position_p95_m);
    hm.points.emplace_back(v, p.heading_median_deg);
    hp.points.emplace_back(v, p.heading_p95_deg);
    sr.points.emplace_back(v, 100 * p.success_rate);
    sv.points.emplace_back(v, 100 * p.visible_success_rate);
  }
  std::vector<Plot> plots;
  plots.emplace_back("position error against " + x, x, "cm");
  plots.back().add(pm).add(pp);
  plots.emplace_back("heading error against " + x, x, "deg");
  plots.back().add(hm).add(hp);
  plots.emplace_back("success rate against " + x, x, "%");
  plots.back().add(sr).add(sv).yRange(0, 105).legendBottom();
  writeStackedPlots(path, plots, 960, 360);
}

// Two parameters: heat maps of success and median position error.
void heatMaps(const nlohmann::json& definition, const std::vector<SweepPointResult>& points,
              const std::string& path) {
  const std::vector<std::string> names = paramNames(definition);
  const int nx = definition["params"][1]["steps"].get<int>();
  const int ny = definition["params"][0]["steps"].get<int>();
  const int cw = std::max(60, 720 / nx), ch = std::max(40, 360 / ny);
  const int left = 120, top = 50, bottom = 60;
  const auto map = [&](const std::string& title,
                       const std::function<double(const SweepPointResult&)>& get, double lo,
                       double hi, const std::string& unit, int decimals) {
    cv::Mat img(top + ny * ch + bottom, left + nx * cw + 20, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(img, title, {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {40, 40, 40}, 1, cv::LINE_AA);
    for (const SweepPointResult& p : points) {
      const int row = p.index / nx, col = p.index % nx;
      const double v = get(p);
      cv::Scalar color(220, 220, 220);
      if (std::isfinite(v)) {
        const double t = std::clamp((v - lo) / std::max(hi - lo, 1e-12), 0.0, 1.0);
        cv::Mat c(1, 1, CV_8U, cv::Scalar(static_cast<int>(255 * t)));
        cv::applyColorMap(c, c, cv::COLORMAP_VIRIDIS);
        const cv::Vec3b b = c.at<cv::Vec3b>(0, 0);
        color = cv::Scalar(b[0], b[1], b[2]);
      }
      const cv::Rect r(left + col * cw, top + row * ch, cw - 2, ch - 2);
      cv::rectangle(img, r, color, cv::FILLED);
      cv::putText(img, std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "-",
                  {r.x + 6, r.y + ch / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1,
                  cv::LINE_AA);
      if (row == ny - 1)
        cv::putText(img, number(p.values.at(1)), {r.x + 4, top + ny * ch + 20},
                    cv::FONT_HERSHEY_SIMPLEX, 0.42, {40, 40, 40}, 1, cv::LINE_AA);
      if (col == 0)
        cv::putText(img, number(p.values.at(0)), {10, r.y + ch / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX,
                    0.42, {40, 40, 40}, 1, cv::LINE_AA);
    }
    cv::putText(img, names[1] + " (columns), " + names[0] + " (rows); " + unit,
                {10, top + ny * ch + 48}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {40, 40, 40}, 1,
                cv::LINE_AA);
    return img;
  };
  double worst = 0.0;
  for (const SweepPointResult& p : points) {
    if (std::isfinite(p.position_median_m)) worst = std::max(worst, 100 * p.position_median_m);
  }
  cv::Mat a = map(
      "success rate (%)", [](const SweepPointResult& p) { return 100 * p.success_rate; }, 100, 0,
      "%", 1);
  cv::Mat b = map(
      "median position error (cm)",
      [](const SweepPointResult& p) { return 100 * p.position_median_m; }, 0, worst, "cm", 1);
  cv::Mat both;
  cv::vconcat(a, b, both);
  writePng(path, both);
}

// The figures of one point's evaluation and mirror.
SweepPointResult pointResult(const SweepPoint& point, const PointSetup& setup,
                             const EvalResult& r) {
  SweepPointResult p;
  p.index = point.index;
  p.values = point.values;
  const auto median = [](const ErrorStats& e) {
    return e.count ? e.median : SweepPointResult::kNone;
  };
  const auto p95 = [](const ErrorStats& e) { return e.count ? e.p95 : SweepPointResult::kNone; };
  const auto rate = [](const ScoreSummary& s) {
    return s.frames > 0 ? s.success_rate : SweepPointResult::kNone;
  };
  p.frames = r.summary.frames;
  p.success_rate = rate(r.summary);
  p.position_median_m = median(r.summary.position_m);
  p.position_p95_m = p95(r.summary.position_m);
  p.position_max_m =
      r.summary.position_m.count ? r.summary.position_m.max : SweepPointResult::kNone;
  p.with_pose_rate = r.summary.frames > 0
                         ? static_cast<double>(r.summary.with_pose) / r.summary.frames
                         : SweepPointResult::kNone;
  p.heading_median_deg = median(r.summary.heading_deg);
  p.heading_p95_deg = p95(r.summary.heading_deg);
  p.visible_success_rate = rate(r.visible);
  p.calibration_max_error_m = r.calib_max_error_m;
  p.calibration_reach_m = setup.eval.calib_max_distance_m;
  p.wall_s = r.wall_s;
  p.render_ms = r.render_ms;
  p.localize_ms = r.localize_ms;
  p.summary = summaryJson(r);

  const OmniCamera camera(setup.scene.mirror);
  p.xi = camera.xi();
  p.horizon_radius_px = camera.horizonRadiusPx();
  const auto radial = [&](double distance_m) {
    const std::optional<GroundResolution> g = camera.groundResolution(distance_m);
    return g ? g->radial_cm_per_px : SweepPointResult::kNone;
  };
  p.radial_cm_per_px_at_2m = radial(2.0);
  p.radial_cm_per_px_at_4m = radial(4.0);
  p.radial_cm_per_px_at_8m = radial(8.0);
  MirrorInfoOptions mi;
  mi.calib_degree = setup.eval.calib_degree;
  mi.calib_max_distance_m = setup.eval.calib_max_distance_m;
  p.resolution = mirrorInfo(camera, mi);
  p.resolution.erase("calibration");
  return p;
}

}  // namespace

std::vector<double> SweepParam::values() const {
  std::vector<double> v;
  for (int i = 0; i < steps; ++i)
    v.push_back(steps == 1 ? from : from + (to - from) * i / (steps - 1));
  return v;
}

SweepParam parseSweepParam(const std::string& text) {
  const std::string usage = "parameter '" + text + "': expected PATH=FROM:TO:STEPS";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument(usage);
  SweepParam p;
  p.path = text.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream rest(text.substr(eq + 1));
  for (std::string part; std::getline(rest, part, ':');) parts.push_back(part);
  if (parts.size() != 3) throw std::invalid_argument(usage);
  const auto number = [&](const std::string& s) {
    const std::optional<double> v = parseNumber(s);
    if (!v) throw std::invalid_argument(usage + " ('" + s + "' is not a number)");
    return *v;
  };
  p.from = number(parts[0]);
  p.to = number(parts[1]);
  const double steps = number(parts[2]);
  if (steps < 1 || steps > 1000 || steps != std::floor(steps))
    throw std::invalid_argument(usage + " (STEPS must be a whole number 1 .. 1000)");
  p.steps = static_cast<int>(steps);
  return p;
}

std::vector<std::string> sweepPaths() {
  std::vector<std::string> paths = {
      "mirror.KEY",  "assumed.mirror.KEY", "assumed.field.KEY",    "assumed.field.scale",
      "image.width", "calib.degree",       "calib.max_distance_m", "scene.A.B"};
  for (const auto& [name, knob] : localizerKnobs()) paths.push_back("localizer." + name);
  return paths;
}

void SweepDefinition::check() const {
  if (params.empty() || params.size() > 2)
    throw std::invalid_argument("a sweep takes one or two --param, got " +
                                std::to_string(params.size()));
  if (params.size() == 2 && params[0].path == params[1].path)
    throw std::invalid_argument("both parameters are " + params[0].path);
  if (frames < 1) throw std::invalid_argument("frames per point must be >= 1");
}

std::vector<SweepPoint> sweepPoints(const SweepDefinition& sweep) {
  sweep.check();
  std::vector<SweepPoint> out;
  const std::vector<double> a = sweep.params[0].values();
  const std::vector<double> b =
      sweep.params.size() > 1 ? sweep.params[1].values() : std::vector<double>{};
  for (const double va : a) {
    if (b.empty()) {
      out.push_back({static_cast<int>(out.size()), {va}});
      continue;
    }
    for (const double vb : b) out.push_back({static_cast<int>(out.size()), {va, vb}});
  }
  return out;
}

PointSetup setupPoint(const SweepDefinition& sweep, const SweepPoint& point) {
  nlohmann::json scene_json = readJsonFile(sweep.scene_path);
  const Scene base = sceneFromJson(scene_json, sweep.scene_path);
  // Every key of the mirror spec, the optional ones (mounting) with their defaults.
  nlohmann::json world = toJson(base.mirror), assumed = world;
  nlohmann::json assumed_field = toJson(base.field);
  bool field_assumed = false;
  EvalOptions eval = sweep.eval;
  eval.frames = sweep.frames;
  for (std::size_t i = 0; i < sweep.params.size(); ++i) {
    const std::string& path = sweep.params[i].path;
    const double v = point.values[i];
    const std::string what = "--param " + path;
    if (startsWith(path, "mirror.")) {
      setNumeric(world, path.substr(7), v, what);
      setNumeric(assumed, path.substr(7), v, what);
    } else if (startsWith(path, "assumed.mirror.")) {
      setNumeric(assumed, path.substr(15), v, what);
    } else if (path == "assumed.field.scale") {
      if (!(v > 0)) throw std::invalid_argument(what + " = " + number(v) + ": expected > 0");
      scaleField(assumed_field, v);
      field_assumed = true;
    } else if (startsWith(path, "assumed.field.")) {
      setNumeric(assumed_field, path.substr(14), v, what);
      field_assumed = true;
    } else if (path == "image.width") {
      scaleImage(world, v);
      scaleImage(assumed, v);
    } else if (path == "calib.degree") {
      if (v < 1 || v > 20 || v != std::floor(v))
        throw std::invalid_argument(what + " = " + number(v) + ": expected a whole degree 1 .. 20");
      eval.calib_degree = static_cast<int>(v);
    } else if (path == "calib.max_distance_m") {
      if (!(v > 0 && v <= kMaxCalibrationDistanceM))
        throw std::invalid_argument(what + " = " + number(v) + ": expected (0, " +
                                    number(kMaxCalibrationDistanceM) + "] metres");
      eval.calib_max_distance_m = v;
    } else if (startsWith(path, "scene.")) {
      setNumeric(scene_json, path.substr(6), v, what);
    } else if (startsWith(path, "localizer.") && localizerKnobs().count(path.substr(10)) > 0) {
      localizerKnobs().at(path.substr(10)).set(eval.localizer, v);
    } else {
      std::string known;
      for (const std::string& p : sweepPaths()) known += (known.empty() ? "" : ", ") + p;
      throw std::invalid_argument(what + ": unknown path; known: " + known);
    }
  }
  const std::string label = " at point " + std::to_string(point.index);
  PointSetup setup{sceneFromJson(scene_json, sweep.scene_path), eval,
                   mirrorSpecFromJson(assumed, base.mirror_path + " (assumed" + label + ")"),
                   scene_json.dump() + "\n" + world.dump()};
  setup.scene.mirror = mirrorSpecFromJson(world, base.mirror_path + " (swept" + label + ")");
  setup.eval.assumed_mirror = setup.assumed;
  if (field_assumed) {
    setup.eval.assumed_field =
        fieldSpecFromJson(assumed_field, base.field_path + " (assumed" + label + ")");
  }
  // A mirror that sees the floor all around only to a shorter distance than the
  // calibration's reach is calibrated as far as it sees (less 2 %, off the rim).
  setup.eval.calib_max_distance_m =
      std::min(setup.eval.calib_max_distance_m, 0.98 * OmniCamera(setup.assumed).floorRangeM());
  // The options the localizer checks, checked now rather than mid-sweep.
  setup.eval.localizer.check();
  return setup;
}

const std::vector<SweepColumn>& sweepColumns() {
  using P = SweepPointResult;
  static const std::vector<SweepColumn> columns = {
      {"frames", &P::frames, 0},
      {"success_rate", &P::success_rate, 4},
      {"position_median_m", &P::position_median_m, 4},
      {"position_p95_m", &P::position_p95_m, 4},
      {"position_max_m", &P::position_max_m, 4},
      {"with_pose_rate", &P::with_pose_rate, 4},
      {"heading_median_deg", &P::heading_median_deg, 3},
      {"heading_p95_deg", &P::heading_p95_deg, 3},
      {"visible_success_rate", &P::visible_success_rate, 4},
      {"calibration_max_error_m", &P::calibration_max_error_m, 4},
      {"calibration_reach_m", &P::calibration_reach_m, 2},
      {"xi", &P::xi, 4},
      {"horizon_radius_px", &P::horizon_radius_px, 1},
      {"radial_cm_per_px_at_2m", &P::radial_cm_per_px_at_2m, 2},
      {"radial_cm_per_px_at_4m", &P::radial_cm_per_px_at_4m, 2},
      {"radial_cm_per_px_at_8m", &P::radial_cm_per_px_at_8m, 2},
      {"wall_s", &P::wall_s, 1},
      {"render_ms", &P::render_ms, 1},
      {"localize_ms", &P::localize_ms, 2},
  };
  return columns;
}

nlohmann::json toJson(const SweepPointResult& p) {
  nlohmann::json j = {{"index", p.index}, {"values", p.values}};
  if (!p.error.empty()) {
    j["error"] = p.error;
    return j;
  }
  for (const SweepColumn& c : sweepColumns()) {
    const double v = valueOf(p, c);
    j[c.name] = std::holds_alternative<int SweepPointResult::*>(c.field)
                    ? nlohmann::json(p.*std::get<int SweepPointResult::*>(c.field))
                : std::isfinite(v) ? nlohmann::json(v)
                                   : nlohmann::json(nullptr);
  }
  j["summary"] = p.summary;
  j["resolution"] = p.resolution;
  return j;
}

SweepPointResult sweepPointFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw SpecError(where + ": expected an object");
  const auto need = [&](const std::string& key) -> const nlohmann::json& {
    if (!j.contains(key)) throw SpecError(where + ": no '" + key + "'");
    return j[key];
  };
  const auto fail = [&](const std::string& key, const std::string& expected) {
    throw SpecError(where + ": '" + key + "' " + expected);
  };
  const auto whole = [&](const std::string& key) {
    const nlohmann::json& v = need(key);
    if (!v.is_number_integer() || std::abs(v.get<double>()) > 1e9)
      fail(key, "expected a whole number (at most 1e9 in size)");
    return v.get<int>();
  };
  SweepPointResult p;
  p.index = whole("index");
  if (!need("values").is_array()) fail("values", "expected a list of numbers");
  for (const auto& v : j["values"]) {
    if (!v.is_number()) fail("values", "expected a list of numbers");
    p.values.push_back(v.get<double>());
  }
  if (j.contains("error")) {
    if (!j["error"].is_string() || j["error"].get<std::string>().empty())
      fail("error", "expected the message of the point's failure");
    p.error = j["error"].get<std::string>();
    return p;
  }
  for (const SweepColumn& c : sweepColumns()) {
    const nlohmann::json& v = need(c.name);
    if (const auto* i = std::get_if<int SweepPointResult::*>(&c.field)) {
      p.** i = whole(c.name);
    } else {
      if (!v.is_number() && !v.is_null()) fail(c.name, "expected a number or null");
      p.*std::get<double SweepPointResult::*>(c.field) =
          v.is_null() ? SweepPointResult::kNone : v.get<double>();
    }
  }
  p.summary = j.value("summary", nlohmann::json());
  p.resolution = j.value("resolution", nlohmann::json());
  return p;
}

namespace {

// A file as sweep.json records it: its canonical path and its content's digest.
void recordFile(nlohmann::json& files, const std::string& path) {
  if (path.empty()) return;
  files[fs::weakly_canonical(path).string()] = fileDigest(path);
}

// The first key at which `b` differs from `a` ("frames", "inputs.localizer.near_lines"),
// with both values; nullopt when they are equal.
struct JsonDifference {
  std::string key, a, b;
};
std::optional<JsonDifference> firstDifference(const nlohmann::json& a, const nlohmann::json& b,
                                              const std::string& key = "") {
  if (a == b) return std::nullopt;
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const std::string& k : keys) {
      const std::string sub = key.empty() ? k : key + "." + k;
      if (!a.contains(k) || !b.contains(k))
        return JsonDifference{sub, a.contains(k) ? a[k].dump() : "absent",
                              b.contains(k) ? b[k].dump() : "absent"};
      if (auto d = firstDifference(a[k], b[k], sub)) return d;
    }
  }
  const auto shortDump = [](const nlohmann::json& j) {
    std::string text = j.dump();
    return text.size() > 200 ? text.substr(0, 200) + "..." : text;
  };
  return JsonDifference{key.empty() ? "(the whole file)" : key, shortDump(a), shortDump(b)};
}

// A shard's sweep.json as sweepJson() writes it, checked key by key before anything reads
// it: a damaged one is an error that names the file and the key, never a division by a
// zero step count or an index past the parameters.
void checkSweepDefinition(const nlohmann::json& def, const std::string& path) {
  JsonObjectReader r(def, path);
  r.string("scene");
  const nlohmann::json& params = r.raw("params");
  if (!params.is_array() || params.empty() || params.size() > 2)
    r.fail("params", "expected a list of one or two parameters");
  long long points = 1;
  for (std::size_t i = 0; i < params.size(); ++i) {
    JsonObjectReader p(params[i], path, "params." + std::to_string(i));
    p.string("path");
    p.number("from");
    p.number("to");
    const int steps = p.integer("steps");
    if (steps < 1 || steps > 1000)
      p.fail("steps", "expected 1 .. 1000, got " + std::to_string(steps));
    p.finish();
    points *= steps;
  }
  if (r.integer("points") != points)
    r.fail("points", "expected " + std::to_string(points) + ", the product of the steps");
  if (r.integer("frames") < 1) r.fail("frames", "expected >= 1");
  const nlohmann::json& seed = r.raw("seed");
  if (!seed.is_null() && !seed.is_number_unsigned())
    r.fail("seed", "expected null or an integer >= 0");
  JsonObjectReader shard = r.object("shard");
  const int count = shard.integer("count");
  if (count < 1) shard.fail("count", "expected >= 1");
  const int index = shard.integer("index");
  if (index < 0 || index >= count)
    shard.fail("index", fmt::format("expected 0 .. {}, got {}", count - 1, index));
  shard.finish();
  if (!r.raw("inputs").is_object()) r.fail("inputs", "expected an object");
  r.finish();
}

// A shard folder read back: its checked sweep.json and its points, each checked against it
// (index in the sweep and in the folder's shard, the grid's values, at most once).
struct ShardFolder {
  std::string dir;
  nlohmann::json definition;
  std::vector<SweepPointResult> points;
};
ShardFolder readShardFolder(const std::string& dir) {
  ShardFolder f{dir, {}, {}};
  const std::string def_path = (fs::path(dir) / "sweep.json").string();
  f.definition = readJsonFile(def_path);
  checkSweepDefinition(f.definition, def_path);
  const nlohmann::json& def = f.definition;
  std::vector<std::vector<double>> grid;  // the values of each point, by index
  {
    SweepDefinition s;
    for (const auto& p : def["params"])
      s.params.push_back({p["path"].get<std::string>(), p["from"].get<double>(),
                          p["to"].get<double>(), p["steps"].get<int>()});
    try {
      for (const SweepPoint& p : sweepPoints(s)) grid.push_back(p.values);
    } catch (const std::invalid_argument& e) {  // SweepDefinition::check(): one path twice
      throw SpecError(def_path + ": field 'params': " + e.what());
    }
  }
  const int shard = def["shard"]["index"].get<int>(), shards = def["shard"]["count"].get<int>();
  const std::string points_path = (fs::path(dir) / "points.json").string();
  const nlohmann::json ps = readJsonFile(points_path);
  if (!ps.is_array()) throw SpecError(points_path + ": expected a list of points");
  std::set<int> seen;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const std::string where = points_path + ": point " + std::to_string(k) + " of the list";
    SweepPointResult p = sweepPointFromJson(ps[k], where);
    if (p.index < 0 || p.index >= static_cast<int>(grid.size()))
      throw SpecError(
          fmt::format("{}: 'index' {}: expected 0 .. {}", where, p.index, grid.size() - 1));
    if (p.index % shards != shard)
      throw SpecError(fmt::format("{}: 'index' {} is not a point of shard {}/{}", where, p.index,
                                  shard, shards));
    if (p.values != grid[static_cast<std::size_t>(p.index)])
      throw SpecError(fmt::format("{}: 'values' {} are not the grid's {} at point {}", where,
                                  nlohmann::json(p.values).dump(),
                                  nlohmann::json(grid[static_cast<std::size_t>(p.index)]).dump(),
                                  p.index));
    if (!seen.insert(p.index).second)
      throw SpecError(fmt::format("{}: point {} is there twice", points_path, p.index));
    f.points.push_back(std::move(p));
  }
  return f;
}

std::string valuesText(const SweepDefinition& sweep, const SweepPoint& point) {
  std::string text;
  for (std::size_t i = 0; i < point.values.size(); ++i)
    text += fmt::format("{}{} = {}", i ? ", " : "", sweep.params[i].path, number(point.values[i]));
  return text;
}

}  // namespace

std::vector<SweepPointResult> runSweep(const SweepDefinition& sweep, int shard, int shards,
                                       const std::function<void(const std::string&)>& log) {
  SweepRunOptions options;
  options.shard = shard;
  options.shards = shards;
  options.log = log;
  return runSweep(sweep, options);
}

std::vector<SweepPointResult> runSweep(const SweepDefinition& sweep, const SweepRunOptions& o) {
  const auto log = [&o](const std::string& line) {
    if (o.log) o.log(line);
  };
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    throw std::invalid_argument(
        fmt::format("shard {} of {}: expected 0 <= I < N", o.shard, o.shards));
  const std::vector<SweepPoint> points = sweepPoints(sweep);
  std::vector<std::pair<SweepPoint, PointSetup>> mine;
  for (const SweepPoint& p : points) {
    PointSetup setup = setupPoint(sweep, p);  // every point: a bad value fails now
    if (p.index % o.shards == o.shard) mine.emplace_back(p, std::move(setup));
  }
  const nlohmann::json definition = sweepJson(sweep, o.shard, o.shards);

  std::map<int, SweepPointResult> done;  // by index: the points finished or failed
  const auto doneList = [&done] {
    std::vector<SweepPointResult> list;
    for (const auto& [index, p] : done) list.push_back(p);
    return list;
  };
  std::optional<OutputFolder> folder;
  if (!o.out_dir.empty()) {
    folder.emplace(o.out_dir, /*lock=*/true);
    const std::string def_path = (fs::path(o.out_dir) / "sweep.json").string();
    const bool earlier = fs::exists(def_path);
    if (o.resume && earlier) {
      const ShardFolder before = readShardFolder(o.out_dir);
      if (const auto d = firstDifference(before.definition, definition))
        throw SpecError(
            fmt::format("--resume: {} is another sweep or shard: '{}' is {} there, {} in this run",
                        def_path, d->key, d->a, d->b));
      for (const SweepPointResult& p : before.points) {
        if (p.error.empty()) done.emplace(p.index, p);
      }
      log(fmt::format("sweep: resuming {}: {} of the shard's {} points done, {} to run", o.out_dir,
                      done.size(), mine.size(), mine.size() - done.size()));
    } else if (o.resume) {
      log(fmt::format("sweep: --resume: {} holds no sweep yet; starting it", o.out_dir));
    } else if (earlier) {
      log(fmt::format("sweep: {} held an earlier run; starting over (--resume keeps its points)",
                      o.out_dir));
    }
    writeSweep(definition, doneList(), o.out_dir);
    folder->keep();  // from now on the folder is a valid partial result
  }
  if (mine.empty())
    log(
        fmt::format("sweep: shard {}/{} holds none of the {} points (more shards than points); "
                    "it writes an empty shard folder",
                    o.shard, o.shards, points.size()));
  else if (static_cast<std::size_t>(o.shards) > points.size())
    log(fmt::format("sweep: warning: {} shards for {} points; shards {} .. {} will be empty",
                    o.shards, points.size(), points.size(), o.shards - 1));

  // The last point's frames, for the next point if its true scene is the same.
  RenderedFrames rendered;
  for (const auto& [point, setup] : mine) {
    if (done.count(point.index) > 0) continue;
    EvalOptions eval = setup.eval;
    eval.reuse = &rendered;
    eval.scene_key = setup.scene_key;
    // Progress within a point: a 2048 px point runs for a minute or more.
    double last_report = 0.0;
    if (o.log) {
      eval.progress = [&, index = point.index](int frames_done, int total, double seconds) {
        if (seconds - last_report < 10.0 || frames_done == total) return;
        last_report = seconds;
        log(fmt::format("sweep point {}/{}: {}/{} frames, {:.1f} frames/s", index + 1,
                        points.size(), frames_done, total, frames_done / std::max(seconds, 1e-9)));
      };
    }
    SweepPointResult result;
    try {
      const EvalResult r = evaluateScene(setup.scene, eval);
      result = pointResult(point, setup, r);
      log(fmt::format(
          "sweep point {}/{} ({}): success {:.1f} %, position median {}, {:.1f} s{}",
          point.index + 1, points.size(), valuesText(sweep, point), 100 * r.summary.success_rate,
          std::isfinite(result.position_median_m)
              ? fmt::format("{:.1f} cm", 100 * result.position_median_m)
              : std::string("–"),
          r.wall_s, r.frames_rendered == 0 ? " (the last point's frames: the same scene)" : ""));
    } catch (const std::exception& e) {
      result = SweepPointResult{};
      result.index = point.index;
      result.values = point.values;
      result.error = e.what();
      log(fmt::format("sweep point {}/{} ({}) failed: {}", point.index + 1, points.size(),
                      valuesText(sweep, point), result.error));
    }
    done[point.index] = std::move(result);
    if (!o.out_dir.empty()) writeSweep(definition, doneList(), o.out_dir);
  }
  return doneList();
}

nlohmann::json sweepJson(const SweepDefinition& sweep, int shard, int shards) {
  nlohmann::json params = nlohmann::json::array();
  for (const SweepParam& p : sweep.params)
    params.push_back({{"path", p.path}, {"from", p.from}, {"to", p.to}, {"steps", p.steps}});
  int points = 1;
  for (const SweepParam& p : sweep.params) points *= p.steps;

  const Scene scene = loadScene(sweep.scene_path);
  nlohmann::json files = nlohmann::json::object();
  for (const std::string& path :
       {sweep.scene_path, scene.field_path, scene.mirror_path, scene.body_asset, scene.goal_asset,
        sweep.eval.mask_path, sweep.eval.calib_path})
    recordFile(files, path);
  for (const PlacedAsset& robot : scene.robots) recordFile(files, robot.asset_path);

  const LocalizerOptions& l = sweep.eval.localizer;
  nlohmann::json localizer = {
      {"canny.backend", cannyBackendName(l.canny.backend)},
      {"canny.thresholds_from_image", l.canny.thresholds_from_image},
      {"canny.high_factor", l.canny.high_factor},
      {"canny.low_factor", l.canny.low_factor},
  };
  for (const auto& [name, knob] : localizerKnobs()) {
    const double v = knob.get(l);
    localizer[name] = knob.flag ? nlohmann::json(v != 0.0) : nlohmann::json(v);
  }
  // The OpenGL backend asked for (--gl, else OMNIPITCH_GL); none: GlContext's default.
  // llvmpipe gives the same bytes through either, a GPU need not.
  const std::optional<GlBackend> gl = sweep.eval.gl ? sweep.eval.gl : glBackendFromEnvironment();
  const auto pathOrNull = [](const std::string& path) {
    return path.empty() ? nlohmann::json(nullptr)
                        : nlohmann::json(fs::weakly_canonical(path).string());
  };
  return {{"scene", fs::weakly_canonical(sweep.scene_path).string()},
          {"params", params},
          {"points", points},
          {"frames", sweep.frames},
          {"seed", sweep.eval.seed ? nlohmann::json(*sweep.eval.seed) : nlohmann::json(nullptr)},
          {"shard", {{"index", shard}, {"count", shards}}},
          {"inputs",
           {{"version", versionText()},
            {"files", files},
            {"mask", pathOrNull(sweep.eval.mask_path)},
            {"calibration",
             {{"file", pathOrNull(sweep.eval.calib_path)},
              {"degree", sweep.eval.calib_degree},
              {"max_distance_m", sweep.eval.calib_max_distance_m}}},
            {"localizer", localizer},
            {"gl", gl ? nlohmann::json(glBackendName(*gl)) : nlohmann::json(nullptr)}}}};
}

void writeSweep(const nlohmann::json& definition, std::vector<SweepPointResult> points,
                const std::string& dir_name) {
  const fs::path dir(dir_name);
  OutputFolder folder(dir_name);
  std::sort(points.begin(), points.end(),
            [](const SweepPointResult& a, const SweepPointResult& b) { return a.index < b.index; });
  nlohmann::json list = nlohmann::json::array();
  for (const SweepPointResult& p : points) list.push_back(toJson(p));
  writeFileAtomically((dir / "points.json").string(), list.dump(1) + "\n");
  std::vector<SweepPointResult> ran;
  for (const SweepPointResult& p : points) {
    if (p.error.empty()) ran.push_back(p);
  }
  writeFileAtomically((dir / "sweep.csv").string(), csvTable(definition).csv(ran));
  writeFileAtomically((dir / "sweep.md").string(),
                      markdownText(definition, ran) + incompleteText(definition, points));
  if (definition["params"].size() == 2) {
    heatMaps(definition, ran, (dir / "sweep.png").string());
  } else {
    lineChart(definition, ran, (dir / "sweep.png").string());
  }
  writeFileAtomically((dir / "sweep.json").string(), definition.dump(2) + "\n");
  folder.keep();
}

SweepMergeSummary mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                              bool allow_partial) {
  if (dirs.empty()) throw std::invalid_argument("sweep-merge: no shard folders given");
  std::vector<ShardFolder> shards;
  nlohmann::json definition;  // the first folder's, less its shard
  std::map<int, std::pair<SweepPointResult, std::string>> found;  // index: the point, its folder
  std::set<int> shard_counts;
  for (const std::string& d : dirs) {
    ShardFolder f = readShardFolder(d);
    nlohmann::json def = f.definition;
    def.erase("shard");
    if (definition.is_null()) {
      definition = def;
    } else if (const auto diff = firstDifference(definition, def)) {
      throw SpecError(
          fmt::format("{}/sweep.json is not the sweep of {}/sweep.json: '{}' is {} "
                      "there, {} here",
                      d, dirs.front(), diff->key, diff->a, diff->b));
    }
    shard_counts.insert(f.definition["shard"]["count"].get<int>());
    for (SweepPointResult& p : f.points) {
      if (found.count(p.index) > 0)
        throw SpecError(fmt::format("{}/points.json: point {} is also in {}", d, p.index,
                                    found[p.index].second));
      found.emplace(p.index, std::make_pair(std::move(p), d));
    }
    f.points.clear();
    shards.push_back(std::move(f));
  }
  const int expected = definition["points"].get<int>();
  std::vector<std::string> problems;
  SweepMergeSummary summary;
  summary.points = expected;
  for (const auto& [index, entry] : found) {
    if (entry.first.error.empty()) continue;
    ++summary.failed;
    if (summary.failed <= 3)
      problems.push_back(
          fmt::format("point {} failed in {} ({})", index, entry.second, entry.first.error));
  }
  if (summary.failed > 3) problems.push_back(fmt::format("{} more failed", summary.failed - 3));
  // The points no folder holds: not run yet by a shard given, or of a shard not given.
  std::map<std::string, std::vector<int>> not_run;  // folder: its shard's missing points
  std::vector<int> nowhere;
  for (int i = 0; i < expected; ++i) {
    if (found.count(i) > 0) continue;
    ++summary.missing;
    const ShardFolder* owner = nullptr;
    for (const ShardFolder& f : shards) {
      if (i % f.definition["shard"]["count"].get<int>() ==
          f.definition["shard"]["index"].get<int>())
        owner = &f;
    }
    if (owner) {
      not_run[owner->dir].push_back(i);
    } else {
      nowhere.push_back(i);
    }
  }
  for (const auto& [dir, indices] : not_run)
    problems.push_back(
        fmt::format("{} not run yet in {}",
                    (indices.size() == 1 ? "point " : "points ") + indexList(indices), dir));
  if (!nowhere.empty()) {
    std::string which = (nowhere.size() == 1 ? "point " : "points ") + indexList(nowhere) +
                        " in none of the folders";
    if (shard_counts.size() == 1) {
      std::set<int> absent;
      for (const int i : nowhere) absent.insert(i % *shard_counts.begin());
      std::vector<int> list(absent.begin(), absent.end());
      which += fmt::format(" (no folder of shard{} {} of {} given)", list.size() == 1 ? "" : "s",
                           indexList(list), *shard_counts.begin());
    }
    problems.push_back(which);
  }
  if (!problems.empty() && !allow_partial) {
    std::string text;
    for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
    throw SpecError(
        fmt::format("sweep-merge: {} of {} points are missing or failed: {}; "
                    "--allow-partial merges the points there are",
                    summary.failed + summary.missing, expected, text));
  }
  std::vector<SweepPointResult> points;
  for (auto& [index, entry] : found) points.push_back(std::move(entry.first));
  definition["shard"] = {{"index", 0}, {"count", 1}};
  writeSweep(definition, std::move(points), out_dir);
  return summary;
}

const std::vector<std::string>& sweepTimingColumns() {
  static const std::vector<std::string> columns = {"wall_s", "render_ms", "localize_ms"};
  return columns;
}

}  // namespace omnipitch
