// `omnipitch localize`: the paper's localizer on omni frames, rendered or real.

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "commands.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/harness/localize_debug.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/search_mask.hpp"

namespace omnipitch {
namespace {

struct LocalizeOptions {
  std::string mirror_path, calib_path, field_path, canny = "cpu", format = "csv", debug_dir;
  double inner_radius_px = 0.0;
  std::string mask_path, canny_thresholds;
  std::vector<std::string> images;
};

std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

int runLocalize(const LocalizeOptions& o, const CliIo& io) {
  if (o.mirror_path.empty() == o.calib_path.empty()) {
    throw std::invalid_argument("give exactly one of --mirror and --calib");
  }
  const FieldSpec field = loadFieldSpec(o.field_path);
  std::optional<RadialCalibration> calibration;
  double rim_px = 0.0;  // the mirror's rim; 0 without a mirror
  cv::Size size;
  if (!o.mirror_path.empty()) {
    const OmniCamera camera(loadMirrorSpec(o.mirror_path));
    calibration = calibrateCamera(camera).calibration;
    rim_px = camera.rimRadiusPx();
    size = {camera.spec().width, camera.spec().height};
  } else {
    calibration = RadialCalibration::load(o.calib_path);
  }
  const FieldModel field_model(field);
  LocalizerOptions options;
  options.canny.backend = parseCannyBackend(o.canny);
  parseCannyThresholds(o.canny_thresholds, options.canny);

  std::unique_ptr<Localizer> localizer;
  const bool csv = o.format == "csv";
  if (csv) {
    io.out << "image,ok,x_m,y_m,theta_deg,twin_x_m,twin_y_m,twin_theta_deg,confidence,fit_median_m,"
              "fit_p90_m,fit_within_15cm,reason,canny_device,canny_ms,chains_ms,segments_ms,"
              "rectify_ms,hough_ms,principal_ms,"
              "circle_ms,pose_ms,fit_ms\n";
  }
  for (const std::string& path : o.images) {
    const cv::Mat frame = cv::imread(path, cv::IMREAD_COLOR);
    if (frame.empty())
      throw std::runtime_error(path + ": cannot read the image (PNG or JPEG expected)");
    if (!localizer) {
      if (!size.empty() && frame.size() != size) {
        throw std::runtime_error(path + ": image is " + std::to_string(frame.cols) + "x" +
                                 std::to_string(frame.rows) + ", the mirror spec says " +
                                 std::to_string(size.width) + "x" + std::to_string(size.height));
      }
      size = frame.size();
      localizer = std::make_unique<Localizer>(
          Rectifier::fromCalibration(*calibration), field,
          calibrationSearchMask(*calibration, size, rim_px, o.inner_radius_px, o.mask_path),
          options);
    } else if (frame.size() != size) {
      throw std::runtime_error(path + ": image size differs from the first image's");
    }
    const Localization r = localizer->localize(frame);
    if (!o.debug_dir.empty()) {
      writeLocalizationDebug(o.debug_dir, std::filesystem::path(path).stem().string(), frame, r,
                             *calibration, field_model);
    }
    const PoseEstimate& e = r.estimate;
    const double confidence = e.ok ? e.confidence : 0.0;
    const double deg = 180.0 / M_PI;
    const StageTimes& t = r.ms;
    if (csv) {
      io.out << path << "," << (e.ok ? 1 : 0) << ",";
      if (e.ok) {
        io.out << fixed(e.field_from_robot.x(), 4) << "," << fixed(e.field_from_robot.y(), 4) << ","
               << fixed(e.field_from_robot.theta * deg, 3) << "," << fixed(e.twin.x(), 4) << ","
               << fixed(e.twin.y(), 4) << "," << fixed(e.twin.theta * deg, 3) << ",";
      } else {
        io.out << ",,,,,,";
      }
      io.out << fixed(confidence, 3) << ",";
      if (e.ok && r.fit.on_field > 0) {
        io.out << fixed(r.fit.median_distance_m, 4) << "," << fixed(r.fit.p90_distance_m, 4) << ","
               << fixed(r.fit.within_15cm, 3);
      } else {
        io.out << ",,";
      }
      io.out << "," << e.reason << "," << r.device << "," << fixed(t.canny, 2) << ","
             << fixed(t.chains, 2) << "," << fixed(t.segments, 2) << "," << fixed(t.rectify, 2)
             << "," << fixed(t.hough, 2) << "," << fixed(t.principal, 2) << ","
             << fixed(t.circle, 2) << "," << fixed(t.pose, 2) << "," << fixed(t.fit, 2) << "\n";
    } else {
      nlohmann::json j = {{"image", path},
                          {"ok", e.ok},
                          {"confidence", confidence},
                          {"reason", e.reason},
                          {"canny_device", r.device},
                          {"ms",
                           {{"canny", t.canny},
                            {"chains", t.chains},
                            {"segments", t.segments},
                            {"rectify", t.rectify},
                            {"hough", t.hough},
                            {"principal", t.principal},
                            {"circle", t.circle},
                            {"pose", t.pose},
                            {"fit", t.fit}}}};
      if (e.ok) {
        j["x_m"] = e.field_from_robot.x();
        j["y_m"] = e.field_from_robot.y();
        j["theta_deg"] = e.field_from_robot.theta * deg;
        if (r.fit.on_field > 0) {
          j["fit_median_m"] = r.fit.median_distance_m;
          j["fit_p90_m"] = r.fit.p90_distance_m;
          j["fit_within_15cm"] = r.fit.within_15cm;
        }
        j["twin"] = {{"x_m", e.twin.x()}, {"y_m", e.twin.y()}, {"theta_deg", e.twin.theta * deg}};
      }
      io.out << j.dump() << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

void addLocalizeCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<LocalizeOptions>();
  CLI::App* cmd = app.add_subcommand("localize",
                                     "Localize omni frames with the reference paper's method: one "
                                     "line per image (CSV or JSON lines)");
  cmd->add_option("--mirror", o->mirror_path,
                  "mirror spec: rectify through its degree-8 radial calibration");
  cmd->add_option("--calib", o->calib_path,
                  "radial calibration (omnipitch mirror calibrate) instead of --mirror");
  cmd->add_option("--field", o->field_path, "field spec (JSON, see scenes/fields/)")->required();
  cmd->add_option("--canny", o->canny, "Canny backend: cpu or opencl")
      ->check(CLI::IsMember({"cpu", "opencl"}));
  cmd->add_option("--canny-thresholds", o->canny_thresholds, kCannyThresholdsHelp);
  cmd->add_option("--format", o->format, "output: csv or jsonl")
      ->check(CLI::IsMember({"csv", "jsonl"}));
  cmd->add_option("--mask", o->mask_path,
                  "PNG, 0 where pixels are never searched (struts, the robot's body); "
                  "`calib mask` derives one from frames; and-ed with the calibration's own");
  cmd->add_option("--inner-radius", o->inner_radius_px,
                  "pixels around the center hidden by the robot's own body (default: a quarter of "
                  "the mirror rim's radius, or of the calibration's reach with --calib)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option(
      "--debug-dir", o->debug_dir,
      "write <image>_omni.png (segments, circle candidates, center and the field model at the "
      "estimated pose over the frame) and "
      "<image>_top.png (the field model and the rectified segments at the estimated pose)");
  cmd->add_option("IMAGE", o->images, "omni frames (PNG or JPEG)")->required();
  cmd->callback([&action, &io, o] { action = [&io, o] { return runLocalize(*o, io); }; });
}

}  // namespace omnipitch
