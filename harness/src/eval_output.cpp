// What an evaluation writes for other tools: summary.json's object and frames.csv's text
// (eval_report.cpp writes the files, with the report and the plots).

#include <nlohmann/json.hpp>

#include <string>

#include "omnipitch/common/units.hpp"
#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/report/table.hpp"

namespace omnipitch {

namespace {

nlohmann::json statsJson(const ErrorStats& s) {
  if (s.count == 0) return nullptr;
  return {{"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

nlohmann::json rateJson(const ScoreSummary& s) {
  return s.frames > 0 ? nlohmann::json(s.success_rate) : nlohmann::json(nullptr);
}

nlohmann::json summaryBody(const ScoreSummary& s) {
  return {{"frames", s.frames},
          {"with_pose", s.with_pose},
          {"success_rate", rateJson(s)},
          {"position_error_m", statsJson(s.position_m)},
          {"heading_error_deg", statsJson(s.heading_deg)}};
}

}  // namespace

nlohmann::json summaryJson(const EvalResult& r) {
  nlohmann::json j = {
      {"scene", r.scene_path},
      {"frames", r.summary.frames},
      {"seed", r.seed},
      {"canny_backend", r.canny_backend},
      {"canny_device", r.canny_device},
      {"opencl_device",
       r.opencl_device.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.opencl_device)},
      {"gl", r.gl.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.gl)},
      {"success_thresholds",
       {{"position_m", r.right.position_m}, {"heading_deg", r.right.heading_deg}}},
      {"with_pose", r.summary.with_pose},
      {"success_rate", rateJson(r.summary)},
      {"mode", r.mode},
      {"folded", !r.unfolded},
      {"position_error_m", statsJson(r.summary.position_m)},
      {"heading_error_deg", statsJson(r.summary.heading_deg)},
      {"absolute_position_error_m", statsJson(r.summary.absolute_position_m)},
      {"absolute_heading_error_deg", statsJson(r.summary.absolute_heading_deg)},
      {"circle_visible", summaryBody(r.visible)},
      {"timing_ms", {{"render", r.render_ms}, {"canny", r.canny_ms}, {"localize", r.localize_ms}}},
      {"calibration_max_error_m", r.calib_max_error_m},
      {"center_check", r.center_check ? nlohmann::json{{"frames", r.center_check->frames},
                                                       {"offset_px",
                                                        {r.center_check->offset_px.x(),
                                                         r.center_check->offset_px.y()}},
                                                       {"off", r.center_check->off}}
                                      : nlohmann::json()},
      {"wall_s", r.wall_s}};
  j["circle_visible"]["min_visibility"] = kVisibleCircle;
  if (r.unfolded) {
    j["right_half_share"] = r.right_half_share;
    j["wrong_half_share"] = r.wrong_half_share;
    j["half_unknown_share"] = r.half_unknown_share;
  }
  if (r.track) {
    const TrackSummary& t = r.track_summary;
    nlohmann::json kidnaps = nlohmann::json::array();
    for (const KidnapRecovery& k : t.kidnaps) {
      kidnaps.push_back({{"frame", k.frame},
                         {"mirrored", k.mirrored},
                         {"frames_to_recovery", k.frames_to_recovery < 0
                                                    ? nlohmann::json(nullptr)
                                                    : nlohmann::json(k.frames_to_recovery)}});
    }
    j["track"] = {{"right_half_share", r.right_half_share},
                  {"right_half_share_after_1s", t.right_half_share_after_1s},

                  {"frames_lost", t.frames_lost},
                  {"relocalizations", t.relocalizations},
                  {"kidnaps", kidnaps},
                  {"tracker_ms", r.localize_ms},
                  {"frames_slipping", t.frames_slipping},
                  {"odometry",
                   {{"scale_x", t.odometry_scale.x()},
                    {"scale_y", t.odometry_scale.y()},
                    {"drift_deg_per_m", t.odometry_drift_rad_per_m * kDegPerRad}}}};
  }
  j["by_visibility"] = nlohmann::json::array();
  for (const VisibilityBin& b : r.by_visibility) {
    nlohmann::json e = summaryBody(b.summary);
    e["min"] = b.min;
    e["max"] = b.max;
    j["by_visibility"].push_back(e);
  }
  j["by_distance"] = nlohmann::json::array();
  for (const DistanceBin& b : r.by_distance) {
    nlohmann::json e = summaryBody(b.summary);
    e["min_m"] = b.min_m;
    e["max_m"] = b.max_m;
    j["by_distance"].push_back(e);
  }
  return j;
}

std::string framesCsv(const EvalResult& r) {
  const double deg = kDegPerRad;
  using F = FrameRecord;
  // A value of the estimate: empty for a frame without a pose.
  const auto est = [](std::function<double(const F&)> get, int decimals) {
    return [get = std::move(get), decimals](const F& f) {
      return f.ok ? Cell(get(f), decimals) : Cell();
    };
  };
  const Table<F> table({
      {"frame", [](const F& f) { return Cell::whole(f.frame); }},
      {"true_x_m", [](const F& f) { return Cell(f.truth.x(), 4); }},
      {"true_y_m", [](const F& f) { return Cell(f.truth.y(), 4); }},
      {"true_theta_deg", [&](const F& f) { return Cell(wrapAngle(f.truth.theta) * deg, 3); }},
      {"circle_visible", [](const F& f) { return Cell(f.circle_visible, 4); }},
      {"ok", [](const F& f) { return Cell::flag(f.ok); }},
      {"reason", [](const F& f) { return Cell::text(poseFailureText(f.failure)); }},
      {"x_m", est([](const F& f) { return f.estimate.x(); }, 4)},
      {"y_m", est([](const F& f) { return f.estimate.y(); }, 4)},
      {"theta_deg", est([&](const F& f) { return f.estimate.theta * deg; }, 3)},
      {"twin_x_m", est([](const F& f) { return f.twin.x(); }, 4)},
      {"twin_y_m", est([](const F& f) { return f.twin.y(); }, 4)},
      {"twin_theta_deg", est([&](const F& f) { return f.twin.theta * deg; }, 3)},
      {"confidence", est([](const F& f) { return f.confidence; }, 3)},
      {"position_error_m", est([](const F& f) { return f.score.folded.position_m; }, 4)},
      {"heading_error_deg", est([](const F& f) { return f.score.folded.heading_deg; }, 3)},
      {"absolute_position_error_m", est([](const F& f) { return f.score.absolute.position_m; }, 4)},
      {"absolute_heading_error_deg",
       est([](const F& f) { return f.score.absolute.heading_deg; }, 3)},
      {"success", [&](const F& f) { return Cell::flag(f.ok && isSuccess(f.score, r.right)); }},
      {"true_center_x_m", [](const F& f) { return Cell(f.true_center_m.x(), 4); }},
      {"true_center_y_m", [](const F& f) { return Cell(f.true_center_m.y(), 4); }},
      {"estimated_center_x_m", est([](const F& f) { return f.estimated_center_m.x(); }, 4)},
      {"estimated_center_y_m", est([](const F& f) { return f.estimated_center_m.y(); }, 4)},
      {"render_ms", [](const F& f) { return Cell(f.render_ms, 2); }},
      {"canny_ms", [](const F& f) { return Cell(f.canny_ms, 2); }},
      {"localize_ms", [](const F& f) { return Cell(f.localize_ms, 2); }},
      {"status",
       [](const F& f) { return f.status ? Cell::text(trackStatusText(*f.status)) : Cell(); }},
      {"half_probability",
       [](const F& f) { return f.status ? Cell(f.half_probability, 4) : Cell(); }},
      {"half",
       [](const F& f) {
         return f.status && f.ok ? Cell::text(f.half_known ? "known" : "unknown") : Cell();
       }},
      {"odometry_scale_x",
       [](const F& f) { return f.status && f.ok ? Cell(f.odometry_scale.x(), 4) : Cell(); }},
      {"odometry_scale_y",
       [](const F& f) { return f.status && f.ok ? Cell(f.odometry_scale.y(), 4) : Cell(); }},
      {"odometry_drift_deg_per_m",
       [](const F& f) {
         return f.status && f.ok ? Cell(f.odometry_drift_rad_per_m * kDegPerRad, 3) : Cell();
       }},
      {"slipping", [](const F& f) { return f.status ? Cell::flag(f.slipping) : Cell(); }},
      {"fit_inlier_fraction", [](const F& f) { return Cell(f.fit_inlier_fraction, 3); }},
      {"lines_beyond_field", [](const F& f) { return Cell::whole(f.lines_beyond); }},
      {"line_support", [](const F& f) { return Cell(f.line_support, 3); }},
      {"near_lines", [](const F& f) { return Cell::whole(f.near_lines); }},
  });
  return table.csv(r.records);
}

}  // namespace omnipitch
