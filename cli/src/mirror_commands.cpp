// `omnipitch mirror ...`: the camera model from the command line.

#include <fmt/format.h>

#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/harness/mirror_info.hpp"
#include "omnipitch/mirror/camera_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {
namespace {

// Enough digits that a round trip through text loses nothing a test can see (1e-9 px).
std::string formatNumber(double v) { return fmt::format("{:.12g}", v); }

// Reads whitespace-separated lines of exactly `n` numbers; blank lines and lines starting
// with '#' pass through as they are. Calls `emit` with each parsed line.
template <typename Emit>
void forEachNumberLine(std::istream& in, std::ostream& out, int n, const char* what, Emit emit) {
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') {
      out << line << "\n";
      continue;
    }
    std::istringstream fields(line);
    std::vector<double> v;
    bool ok = true;
    for (std::string word; ok && fields >> word;) {
      const std::optional<double> x = parseNumber(word);
      ok = x.has_value() && static_cast<int>(v.size()) < n;
      if (ok) v.push_back(*x);
    }
    if (!ok || static_cast<int>(v.size()) != n) {
      throw InputError("stdin line " + std::to_string(line_no) + ": expected " + what + ", got '" +
                       line + "'");
    }
    emit(v);
  }
}

struct FileArg {
  std::string mirror_path;
};

// A mirror spec (scenes/mirrors/), or a camera file (scenes/cameras/, with its "kind").
std::unique_ptr<CameraModel> loadAnyCamera(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  if (j.is_object() && j.contains("kind")) return loadCamera(path);
  return std::make_unique<OmniCamera>(mirrorSpecFromJson(j, path));
}

// mirror info
void addMirrorInfo(CLI::App* mirror, const CliIo& io, CliAction& action) {
  auto opts = std::make_shared<FileArg>();
  auto json = std::make_shared<bool>(false);
  auto calib = std::make_shared<MirrorInfoOptions>();
  CLI::App* cmd = mirror->add_subcommand(
      "info",
      "Parameters, unified model, horizon, floor range, ground resolution and calibration fit");
  cmd->add_option("MIRROR", opts->mirror_path,
                  "mirror spec (scenes/mirrors/) or camera file (scenes/cameras/)")
      ->required();
  cmd->add_flag("--json", *json, "print one JSON object instead of text");
  cmd->add_option("--degree", calib->calib_degree, "degree of the radial polynomial fitted")
      ->default_val(kDefaultCalibrationDegree)
      ->check(CLI::Range(1, 20));
  cmd->add_option("--calib-range", calib->calib_max_distance_m,
                  "floor distance the fit covers, metres")
      ->default_val(kDefaultCalibrationDistanceM)
      ->check(positiveUpTo(100));
  cmd->callback([&action, &io, opts, json, calib] {
    action = [&io, opts, json, calib] {
      const nlohmann::json info = mirrorInfo(*loadAnyCamera(opts->mirror_path), *calib);
      if (*json) {
        io.out << info.dump(2) << "\n";
      } else {
        printMirrorInfo(info, io.out);
      }
      return kExitOk;
    };
  });
}

// mirror project, mirror ground: a camera query per stdin line.
void addMirrorQueries(CLI::App* mirror, const CliIo& io, CliAction& action) {
  const auto addLineCommand = [&](const char* name, const char* help, int count, const char* what,
                                  auto query) {
    auto opts = std::make_shared<FileArg>();
    CLI::App* cmd = mirror->add_subcommand(name, help);
    cmd->add_option("MIRROR", opts->mirror_path, "mirror spec (JSON)")->required();
    cmd->callback([&action, &io, opts, count, what, query] {
      action = [&io, opts, count, what, query] {
        const OmniCamera camera(loadMirrorSpec(opts->mirror_path));
        forEachNumberLine(io.in, io.out, count, what, [&](const std::vector<double>& v) {
          const std::optional<Eigen::Vector2d> r = query(camera, v);
          io.out << (r ? formatNumber(r->x()) + " " + formatNumber(r->y()) : "none") << "\n";
        });
        return kExitOk;
      };
    });
  };
  addLineCommand(
      "project", "Read 'x y z' lines (metres, robot frame, z up) from stdin; print 'u v' or 'none'",
      3, "three numbers 'x y z'", [](const OmniCamera& camera, const std::vector<double>& p) {
        return camera.project({p[0], p[1], p[2]});
      });
  addLineCommand(
      "ground", "Read 'u v' pixel lines from stdin; print the floor point 'x y' (metres) or 'none'",
      2, "two numbers 'u v'", [](const OmniCamera& camera, const std::vector<double>& q) {
        return camera.pixelToFloor({q[0], q[1]});
      });
}

// mirror calibrate
void addMirrorCalibrate(CLI::App* mirror, const CliIo& io, CliAction& action) {
  struct Opts {
    std::string mirror_path, out_path;
    int degree = kDefaultCalibrationDegree;
    double max_distance_m = kDefaultCalibrationDistanceM;
  };
  auto opts = std::make_shared<Opts>();
  CLI::App* cmd = mirror->add_subcommand(
      "calibrate", "Fit the radial polynomial calibration of a mirror and save it as JSON");
  cmd->add_option("MIRROR", opts->mirror_path,
                  "mirror spec (scenes/mirrors/) or camera file (scenes/cameras/)")
      ->required();
  cmd->add_option("--out", opts->out_path, "calibration file to write")->required();
  cmd->add_option("--degree", opts->degree, "polynomial degree")
      ->default_val(kDefaultCalibrationDegree)
      ->check(CLI::Range(1, 20));
  cmd->add_option("--max-distance", opts->max_distance_m, "floor distance the fit covers, metres")
      ->default_val(kDefaultCalibrationDistanceM)
      ->check(positiveUpTo(100));
  cmd->callback([&action, &io, opts] {
    action = [&io, opts] {
      checkOutputFile(opts->out_path, FileKind::kJson, "--out");
      const CalibrationFit fit =
          calibrateCamera(*loadAnyCamera(opts->mirror_path), opts->degree, opts->max_distance_m);
      fit.calibration.save(opts->out_path);
      io.out << fmt::format(
          "wrote {}: degree {}, 0 .. {:.2f} m ({:.1f} px), rms {:.2f} cm, max {:.2f} cm\n",
          opts->out_path, opts->degree, opts->max_distance_m, fit.calibration.maxRadiusPx(),
          100 * fit.rms_m, 100 * fit.max_abs_m);
      return kExitOk;
    };
  });
}

}  // namespace

void addMirrorCommands(CLI::App& app, const CliIo& io, CliAction& action) {
  CLI::App* mirror = app.add_subcommand(
      "mirror", "The omnidirectional camera model (hyperbolic mirror + pinhole)");
  mirror->require_subcommand(1);
  addMirrorInfo(mirror, io, action);
  addMirrorQueries(mirror, io, action);
  addMirrorCalibrate(mirror, io, action);
}

}  // namespace omnipitch
