#include "omnipitch/harness/sweep.hpp"

#include <cmath>
#include <optional>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/harness/mirror_info.hpp"
#include "sweep_detail.hpp"

// A point's figures: the columns, their JSON round trip (points.json), and the figures of
// an evaluation.

namespace omnipitch {
namespace sweep_detail {

double valueOf(const SweepPointResult& p, const SweepColumn& c) {
  if (const auto* i = std::get_if<int SweepPointResult::*>(&c.field)) return p.**i;
  return p.*std::get<double SweepPointResult::*>(c.field);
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

  const std::shared_ptr<const CameraModel> camera = sceneCamera(setup.scene);
  const auto* omni = dynamic_cast<const OmniCamera*>(camera.get());
  p.xi = omni ? omni->xi() : SweepPointResult::kNone;
  p.horizon_radius_px = omni ? omni->horizonRadiusPx() : SweepPointResult::kNone;
  const auto radial = [&](double distance_m) {
    const std::optional<GroundResolution> g = camera->groundResolution(distance_m);
    return g ? g->radial_cm_per_px : SweepPointResult::kNone;
  };
  p.radial_cm_per_px_at_2m = radial(2.0);
  p.radial_cm_per_px_at_4m = radial(4.0);
  p.radial_cm_per_px_at_8m = radial(8.0);
  MirrorInfoOptions mi;
  mi.calib_degree = setup.eval.calib_degree;
  mi.calib_max_distance_m = setup.eval.calib_max_distance_m;
  p.resolution = mirrorInfo(*camera, mi);
  p.resolution.erase("calibration");
  return p;
}

}  // namespace sweep_detail

using sweep_detail::valueOf;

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

const std::vector<std::string>& sweepTimingColumns() {
  static const std::vector<std::string> columns = {"wall_s", "render_ms", "localize_ms"};
  return columns;
}

}  // namespace omnipitch
