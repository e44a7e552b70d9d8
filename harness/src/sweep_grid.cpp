#include "omnipitch/harness/sweep.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <type_traits>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/field/field_spec.hpp"
#include "sweep_detail.hpp"

// The sweep's grid and how a point is set up: the parameters, their paths into the scene,
// the mirror, the field and the localizer's options, and the JSON patches that apply them.

namespace omnipitch {
namespace sweep_detail {
namespace {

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

}  // namespace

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
      {"fit.calibration_sd_factor", knob(&L::fit, &ModelFitOptions::calibration_sd_factor)},
      {"fit.inlier_px", knob(&L::fit, &ModelFitOptions::inlier_px)},
      {"fit.refine_inlier_px", knob(&L::fit, &ModelFitOptions::refine_inlier_px)},
      {"fit.edge_share", knob(&L::fit, &ModelFitOptions::edge_share)},
      {"fit.weight_px", knob(&L::fit, &ModelFitOptions::weight_px)},
      {"fit.iterations", knob(&L::fit, &ModelFitOptions::iterations)},
      {"min_inlier_fraction", knob(&L::min_inlier_fraction)},
      {"min_line_support", knob(&L::min_line_support)},
      {"circle_check_votes", knob(&L::circle_check_votes)},
      {"model_fit", knob(&L::model_fit)},
      {"near_lines", knob(&L::near_lines)},
  };
  return knobs;
}

}  // namespace sweep_detail

namespace {

using sweep_detail::localizerKnobs;
using sweep_detail::number;

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The tracker option a path tracker.NAME names; nullptr for any other path.
const TrackerOptionField* trackerField(const std::string& path) {
  if (!startsWith(path, "tracker.")) return nullptr;
  for (const TrackerOptionField& field : trackerOptionFields()) {
    if (field.name == path.substr(8)) return &field;
  }
  return nullptr;
}

// Sets the numeric field at dotted `path` (object keys, array indices) of `j`.
void setNumeric(nlohmann::json& j, const std::string& path, double value, const std::string& what) {
  nlohmann::json* node = &j;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else if (node->is_array() && !part.empty() && part.size() <= 9 &&
               part.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(part) < node->size()) {  // 9 digits: no stoul out of range
      node = &(*node)[std::stoul(part)];
    } else {
      throw InputError(what + ": no field '" + part + "' there");
    }
  }
  if (!node->is_number()) throw InputError(what + ": not a number in the file");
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
  if (eq == std::string::npos || eq == 0) throw InputError(usage);
  SweepParam p;
  p.path = text.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream rest(text.substr(eq + 1));
  for (std::string part; std::getline(rest, part, ':');) parts.push_back(part);
  if (parts.size() != 3) throw InputError(usage);
  const auto number = [&](const std::string& s) {
    const std::optional<double> v = parseNumber(s);
    if (!v) throw InputError(usage + " ('" + s + "' is not a number)");
    return *v;
  };
  p.from = number(parts[0]);
  p.to = number(parts[1]);
  const double steps = number(parts[2]);
  if (steps < 1 || steps > 1000 || steps != std::floor(steps))
    throw InputError(usage + " (STEPS must be a whole number 1 .. 1000)");
  p.steps = static_cast<int>(steps);
  return p;
}

SweepStudy readSweepStudy(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  JsonObjectReader r(j, path);
  SweepStudy study;
  study.scene_path =
      (std::filesystem::path(path).parent_path() / r.string("scene")).lexically_normal().string();
  const nlohmann::json& params = r.raw("params");
  if (!params.is_array() || params.empty())
    r.fail("params", "expected a list of PATH=FROM:TO:STEPS");
  for (const auto& p : params) {
    if (!p.is_string()) r.fail("params", "expected strings PATH=FROM:TO:STEPS");
    try {
      study.params.push_back(parseSweepParam(p.get<std::string>()));
    } catch (const InputError& e) {
      r.fail("params", e.what());
    }
  }
  if (r.has("cameras")) {
    const nlohmann::json& cameras = r.raw("cameras");
    if (!cameras.is_array() || cameras.empty())
      r.fail("cameras", "expected a list of camera files (scenes/cameras/)");
    for (const auto& c : cameras) {
      if (!c.is_string()) r.fail("cameras", "expected camera file paths, relative to the study");
      study.cameras.push_back((std::filesystem::path(path).parent_path() / c.get<std::string>())
                                  .lexically_normal()
                                  .string());
    }
  }
  study.frames = r.integer("frames", study.frames);
  if (study.frames < 1) r.fail("frames", "expected >= 1");
  if (r.has("track")) {
    const nlohmann::json& track = r.raw("track");
    if (!track.is_boolean()) r.fail("track", "expected true or false");
    study.track = track.get<bool>();
  }
  r.finish();
  return study;
}

std::vector<std::string> sweepPaths() {
  std::vector<std::string> paths = {"mirror.KEY",    "assumed.mirror.KEY", "camera.KEY",
                                    "cameras.index", "assumed.field.KEY",  "assumed.field.scale",
                                    "image.width",   "calib.degree",       "calib.max_distance_m",
                                    "scene.A.B"};
  for (const auto& [name, knob] : localizerKnobs()) paths.push_back("localizer." + name);
  for (const TrackerOptionField& field : trackerOptionFields())
    paths.push_back("tracker." + field.name);
  return paths;
}

void SweepDefinition::check() const {
  if (params.empty() || params.size() > 2)
    throw InputError("a sweep takes one or two --param, got " + std::to_string(params.size()));
  if (params.size() == 2 && params[0].path == params[1].path)
    throw InputError("both parameters are " + params[0].path);
  if (frames < 1) throw InputError("frames per point must be >= 1");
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
  // A camera other than the hyperbolic spec is swept by its own keys (camera.KEY).
  nlohmann::json camera = base.camera ? base.camera->json : nlohmann::json();
  bool picked_camera = false;
  nlohmann::json assumed_field = toJson(base.field);
  bool field_assumed = false;
  EvalOptions eval = sweep.eval;
  eval.frames = sweep.frames;
  for (std::size_t i = 0; i < sweep.params.size(); ++i) {
    const std::string& path = sweep.params[i].path;
    const double v = point.values[i];
    const std::string what = "--param " + path;
    const bool mirror_path =
        startsWith(path, "mirror.") || startsWith(path, "assumed.mirror.") || path == "image.width";
    if (mirror_path && base.camera) {
      throw InputError(what + ": the scene's camera is not a hyperbolic mirror spec (" +
                       base.camera->source + "); sweep its keys as camera.KEY");
    }
    if (path == "cameras.index") {
      const int n = static_cast<int>(sweep.cameras.size());
      if (n == 0) throw InputError(what + ": the sweep lists no cameras (a study's \"cameras\")");
      if (!(v >= 0 && v < n && v == std::floor(v)))
        throw InputError(what + " = " + number(v) + ": expected a whole index 0 .. " +
                         std::to_string(n - 1));
      for (const SweepParam& other : sweep.params) {
        if (other.path != path &&
            (startsWith(other.path, "mirror.") || startsWith(other.path, "assumed.mirror.") ||
             startsWith(other.path, "camera.") || other.path == "image.width"))
          throw InputError(what +
                           ": cameras.index picks the whole camera; it does not combine with " +
                           other.path);
      }
      scene_json.erase("mirror");
      scene_json["camera"] =
          std::filesystem::absolute(sweep.cameras[static_cast<std::size_t>(v)]).string();
      picked_camera = true;
    } else if (startsWith(path, "camera.")) {
      if (!base.camera)
        throw InputError(what + ": the scene has no 'camera' (its mirror: mirror.KEY)");
      setNumeric(camera, path.substr(7), v, what);
    } else if (startsWith(path, "mirror.")) {
      setNumeric(world, path.substr(7), v, what);
      setNumeric(assumed, path.substr(7), v, what);
    } else if (startsWith(path, "assumed.mirror.")) {
      setNumeric(assumed, path.substr(15), v, what);
    } else if (path == "assumed.field.scale") {
      if (!(v > 0)) throw InputError(what + " = " + number(v) + ": expected > 0");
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
        throw InputError(what + " = " + number(v) + ": expected a whole degree 1 .. 20");
      eval.calib_degree = static_cast<int>(v);
    } else if (path == "calib.max_distance_m") {
      if (!(v > 0 && v <= kMaxCalibrationDistanceM))
        throw InputError(what + " = " + number(v) + ": expected (0, " +
                         number(kMaxCalibrationDistanceM) + "] metres");
      eval.calib_max_distance_m = v;
    } else if (startsWith(path, "scene.")) {
      setNumeric(scene_json, path.substr(6), v, what);
    } else if (startsWith(path, "localizer.") && localizerKnobs().count(path.substr(10)) > 0) {
      localizerKnobs().at(path.substr(10)).set(eval.localizer, v);
    } else if (const TrackerOptionField* field = trackerField(path)) {
      if (!eval.track)
        throw InputError(what +
                         ": a tracker option; the sweep must track (--track, or "
                         "\"track\": true in the study)");
      field->set(eval.tracker, v);
      eval.tracker.check();
      if (field->real == &TrackerOptions::exposure_frames) eval.tracker_exposure_given = true;
    } else {
      std::string known;
      for (const std::string& p : sweepPaths()) known += (known.empty() ? "" : ", ") + p;
      throw InputError(what + ": unknown path; known: " + known);
    }
  }
  const std::string label = " at point " + std::to_string(point.index);
  PointSetup setup{sceneFromJson(scene_json, sweep.scene_path), eval,
                   base.camera || picked_camera
                       ? base.mirror
                       : mirrorSpecFromJson(assumed, base.mirror_path + " (assumed" + label + ")"),
                   scene_json.dump() + "\n" + (base.camera ? camera : world).dump()};
  if (picked_camera) {
    setup.eval.assumed_mirror.reset();
    sceneCamera(setup.scene);  // checked before any point runs
  } else if (base.camera) {
    setup.scene.camera->json = camera;
    setup.scene.camera->source += " (swept" + label + ")";
  } else {
    setup.scene.mirror = mirrorSpecFromJson(world, base.mirror_path + " (swept" + label + ")");
    setup.eval.assumed_mirror = setup.assumed;
  }
  if (field_assumed) {
    setup.eval.assumed_field =
        fieldSpecFromJson(assumed_field, base.field_path + " (assumed" + label + ")");
  }
  // A mirror that sees the floor all around only to a shorter distance than the
  // calibration's reach is calibrated as far as it sees (less 2 %, off the rim).
  setup.eval.calib_max_distance_m =
      std::min(setup.eval.calib_max_distance_m,
               0.98 * (setup.scene.camera ? sceneCamera(setup.scene)->floorRangeM()
                                          : OmniCamera(setup.assumed).floorRangeM()));
  // The options the localizer checks, checked now rather than mid-sweep.
  setup.eval.localizer.check();
  return setup;
}

}  // namespace omnipitch
