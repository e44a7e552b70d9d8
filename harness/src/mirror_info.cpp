#include "omnipitch/harness/mirror_info.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <string>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {
namespace {

constexpr double kResolutionDistancesM[] = {1, 2, 4, 6, 8, 10};
constexpr double kResidualBandsM[] = {0, 1, 2, 4, 6, 8, 10};

nlohmann::json numberOrNull(std::optional<double> v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// A number of the info in fmt's `spec` (e.g. "{:.2f}"), or "-" where there is none.
std::string cell(const nlohmann::json& v, const char* spec) {
  return v.is_number() ? fmt::format(fmt::runtime(spec), v.get<double>()) : std::string("-");
}

// The hyperbolic mirror's own lines of the report.
void printHyperbolicHeader(const nlohmann::json& info, std::ostream& out) {
  const auto num = [&](const char* key, const char* spec) { return cell(info.at(key), spec); };
  out << "mirror            " << info.at("name").get<std::string>() << "\n"
      << "hyperboloid       a = " << num("a_m", "{:.6g}") << " m, b = " << num("b_m", "{:.6g}")
      << " m, rim radius " << num("rim_radius_m", "{:.4g}") << " m\n"
      << "viewpoint height  " << num("viewpoint_height_m", "{:.4g}") << " m\n"
      << "camera            f = " << num("focal_px", "{:.6g}") << " px, axis at ("
      << num("cx", "{:.2f}") << ", " << num("cy", "{:.2f}") << "), image "
      << info.at("width").get<int>() << " x " << info.at("height").get<int>() << "\n"
      << "mounting          " << (info.at("ideal_mounting").get<bool>() ? "ideal" : "non-ideal")
      << " (tilt " << num("tilt_deg", "{:.4g}") << " deg toward "
      << num("tilt_azimuth_deg", "{:.4g}") << " deg, camera offset ("
      << num("camera_offset_x_m", "{:.4g}") << ", " << num("camera_offset_y_m", "{:.4g}") << ", "
      << num("camera_offset_z_m", "{:.4g}") << ") m, principal offset ("
      << num("principal_offset_u_px", "{:.4g}") << ", " << num("principal_offset_v_px", "{:.4g}")
      << ") px)\n"
      << "unified model     xi = " << num("xi", "{:.6f}")
      << ", gamma = " << num("gamma_px", "{:.4f}") << " px\n"
      << "horizon radius    " << num("horizon_radius_px", "{:.2f}") << " px (ideal mounting)\n"
      << "rim radius        " << num("rim_radius_px", "{:.2f}") << " px (ideal mounting)\n"
      << "floor seen        all around out to " << num("floor_range_m", "{:.2f}") << " m\n\n";
}

}  // namespace

nlohmann::json mirrorInfo(const CameraModel& camera, const MirrorInfoOptions& options) {
  nlohmann::json info;
  if (const auto* omni = dynamic_cast<const OmniCamera*>(&camera)) {
    const MirrorSpec& s = omni->spec();
    info = toJson(s);
    info["ideal_mounting"] = s.mounting.isIdeal();
    info["xi"] = omni->xi();
    info["gamma_px"] = omni->gammaPx();
    info["horizon_radius_px"] = omni->horizonRadiusPx();
  } else {
    info = {{"width", camera.width()},
            {"height", camera.height()},
            {"cx", camera.center().x()},
            {"cy", camera.center().y()},
            {"viewpoint_height_m", camera.viewpoint().z()},
            {"viewpoint_spread_m", camera.viewpointSpreadM()}};
  }
  info["kind"] = camera.kind();
  info["rim_radius_px"] = camera.rimRadiusPx();
  const double range = camera.floorRangeM();
  info["floor_range_m"] = numberOrNull(range);

  nlohmann::json resolution = nlohmann::json::array();
  for (double d : kResolutionDistancesM) {
    const std::optional<GroundResolution> r = camera.groundResolution(d);
    resolution.push_back(
        {{"distance_m", d},
         {"radial_cm_per_px", numberOrNull(r ? std::optional(r->radial_cm_per_px) : std::nullopt)},
         {"tangential_cm_per_px",
          numberOrNull(r ? std::optional(r->tangential_cm_per_px) : std::nullopt)}});
  }
  info["ground_resolution"] = resolution;

  const double fit_range = std::min(options.calib_max_distance_m, range);
  const CalibrationFit fit = calibrateCamera(camera, options.calib_degree, fit_range);
  nlohmann::json bands = nlohmann::json::array();
  for (std::size_t i = 0; i + 1 < std::size(kResidualBandsM); ++i) {
    const double from = kResidualBandsM[i], to = kResidualBandsM[i + 1];
    bands.push_back({{"from_m", from},
                     {"to_m", to},
                     {"max_abs_m", numberOrNull(fit.maxAbsResidual(from, to))}});
  }
  info["calibration"] = {{"degree", options.calib_degree},
                         {"max_distance_m", fit_range},
                         {"max_radius_px", fit.calibration.maxRadiusPx()},
                         {"samples", fit.samples.size()},
                         {"rms_m", fit.rms_m},
                         {"max_abs_m", fit.max_abs_m},
                         {"residual_by_distance", bands}};
  return info;
}

void printMirrorInfo(const nlohmann::json& info, std::ostream& out) {
  const auto num = [&](const char* key, const char* spec) { return cell(info.at(key), spec); };
  if (info.at("kind") != "hyperbolic") {
    out << "camera            " << info.at("kind").get<std::string>() << ", image "
        << info.at("width").get<int>() << " x " << info.at("height").get<int>() << ", axis at ("
        << num("cx", "{:.2f}") << ", " << num("cy", "{:.2f}") << ")\n"
        << "viewpoint         " << num("viewpoint_height_m", "{:.4f}")
        << " m up (nearest the rays); they pass it within "
        << cell(1000.0 * info.at("viewpoint_spread_m").get<double>(), "{:.2f}") << " mm\n"
        << "rim radius        " << num("rim_radius_px", "{:.2f}") << " px\n"
        << "floor seen        all around out to "
        << (info.at("floor_range_m").is_null() ? std::string("the horizon")
                                               : num("floor_range_m", "{:.2f}") + " m")
        << "\n\n";
  } else {
    printHyperbolicHeader(info, out);
  }

  out << "ground resolution (cm per pixel, mean over azimuths)\n"
      << "  distance_m  radial  tangential\n";
  for (const auto& r : info.at("ground_resolution")) {
    out << "  " << fmt::format("{:10.1f}", r.at("distance_m").get<double>()) << "  "
        << fmt::format("{:>6}", cell(r.at("radial_cm_per_px"), "{:.2f}")) << "  "
        << fmt::format("{:>10}", cell(r.at("tangential_cm_per_px"), "{:.2f}")) << "\n";
  }

  const auto& c = info.at("calibration");
  out << "\nradial polynomial calibration: degree " << c.at("degree").get<int>() << ", fitted 0 .. "
      << cell(c.at("max_distance_m"), "{:.1f}") << " m (" << c.at("samples").get<std::size_t>()
      << " samples), rms " << cell(c.at("rms_m"), "{:.4f}") << " m\n"
      << "  floor distance_m   max |residual| cm\n";
  for (const auto& b : c.at("residual_by_distance")) {
    const std::string band =
        fmt::format("{:.0f} .. {:.0f}", b.at("from_m").get<double>(), b.at("to_m").get<double>());
    const std::string value = b.at("max_abs_m").is_number()
                                  ? fmt::format("{:.3f}", 100.0 * b.at("max_abs_m").get<double>())
                                  : std::string("- (not fitted)");
    out << fmt::format("  {:>16}   {}\n", band, value);
  }
}

}  // namespace omnipitch
