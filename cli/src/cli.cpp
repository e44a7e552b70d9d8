#include "omnipitch/cli/cli.hpp"

#include <fmt/format.h>
#include <opencv2/core/utils/logger.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "commands.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/version.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"

namespace omnipitch {

namespace {

const char* const kCannyThresholdsHelp =
    "Canny's hysteresis thresholds: LOW,HIGH on the gradient in grey levels (default 40,100), "
    "or auto: from each frame's median gradient in the search mask (dim or unevenly lit frames)";

const char* const kReportBug =
    "This is a bug in omnipitch, not in your input: please report it with the command line "
    "that ran, its input files and `omnipitch --version`.\n";

}  // namespace

void parseCannyThresholds(const std::string& text, CannyOptions& canny) {
  if (text.empty()) return;
  if (text == "auto") {
    canny.thresholds_from_image = true;
    return;
  }
  const std::size_t comma = text.find(',');
  const std::optional<double> low = parseNumber(text.substr(0, comma));
  const std::optional<double> high =
      comma == std::string::npos ? std::nullopt : parseNumber(text.substr(comma + 1));
  if (!low || !high) throw InputError("'" + text + "': expected LOW,HIGH (grey levels) or auto");
  canny.low_threshold = *low;
  canny.high_threshold = *high;
  canny.thresholds_from_image = false;
  canny.check();
}

Eigen::Vector2i parseImageSize(const std::string& flag, const std::string& text) {
  const std::size_t x = text.find('x');
  const std::optional<double> w =
      x == std::string::npos ? std::nullopt : parseNumber(text.substr(0, x));
  const std::optional<double> h =
      x == std::string::npos ? std::nullopt : parseNumber(text.substr(x + 1));
  if (!w || !h || *w != std::floor(*w) || *h != std::floor(*h) || *w < 1 || *h < 1 ||
      *w > kMaxImageSidePx || *h > kMaxImageSidePx)
    throw InputError(flag + " " + text + ": expected WIDTHxHEIGHT in pixels, e.g. 640x480");
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

CLI::Validator checkedBy(std::function<void(const std::string&)> parse, const std::string& name) {
  return CLI::Validator(
      [parse = std::move(parse)](std::string& value) {
        try {
          parse(value);
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      name);
}

namespace {

CLI::Validator finiteNumber(double lo, double hi, bool open_below) {
  const std::string name = fmt::format("{}{}, {}]", open_below ? "(" : "[", lo, hi);
  return checkedBy(
      [=](const std::string& text) {
        const std::optional<double> parsed = parseNumber(text);
        if (!parsed) throw InputError("'" + text + "': expected a finite number");
        const double v = *parsed;
        if (v < lo || v > hi || (open_below && v == lo))
          throw InputError("'" + text + "': expected a number in " + name);
      },
      "NUMBER in " + name);
}

}  // namespace

CLI::Validator finiteIn(double lo, double hi) { return finiteNumber(lo, hi, false); }
CLI::Validator positiveUpTo(double hi) { return finiteNumber(0, hi, true); }

CLI::Validator wholeNumberFrom(int lo) {
  const std::string expected =
      fmt::format("expected a whole number from {} to {}", lo, std::numeric_limits<int>::max());
  return checkedBy(
      [=](const std::string& text) {
        const std::optional<double> v = parseNumber(text);
        if (!v || *v != std::floor(*v) || *v < lo || *v > double(std::numeric_limits<int>::max()))
          throw InputError("'" + text + "': " + expected);
      },
      fmt::format("INTEGER >= {}", lo));
}

CLI::Option* addCannyThresholdsOption(CLI::App* cmd, std::string& text) {
  return cmd->add_option("--canny-thresholds", text, kCannyThresholdsHelp)
      ->check(checkedBy(
          [](const std::string& value) {
            CannyOptions scratch;
            parseCannyThresholds(value, scratch);
          },
          "LOW,HIGH|auto"));
}

CLI::Option* addGlOption(CLI::App* cmd, std::string& text) {
  return cmd
      ->add_option("--gl", text,
                   "the renderer's OpenGL backend: osmesa (software, llvmpipe), egl (a GPU "
                   "when there is one, else llvmpipe without a window: the same bytes as "
                   "osmesa) or auto (default: OMNIPITCH_GL's, else osmesa, else egl)")
      ->check(checkedBy([](const std::string& value) { parseGlBackend(value, ""); },
                        "osmesa|egl|auto"));
}

CLI::Option* addForceFlag(CLI::App* cmd, bool& force) {
  return cmd->add_flag("--force", force,
                       "write into the output folder even when it holds another command's "
                       "results (their files stay beside the new ones)");
}

std::optional<GlBackend> glBackendOption(const std::string& text) {
  return text.empty() ? std::nullopt : parseGlBackend(text, "--gl");
}

void addEvalFlags(CLI::App* cmd, EvalFlags& flags) {
  cmd->add_option("--seed", flags.seed, "replace the scene's seed (sensor noise, carpet)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--canny", flags.canny, "Canny backend: cpu or opencl")
      ->check(CLI::IsMember({"cpu", "opencl"}));
  addCannyThresholdsOption(cmd, flags.canny_thresholds);
  addGlOption(cmd, flags.gl);
  cmd->add_option("--mask", flags.mask,
                  "a search mask PNG (`calib mask`) for every frame, and-ed with the "
                  "calibration's own");
  cmd->add_flag("--paper-only", flags.paper_only,
                "the reference paper's pipeline alone: no line hypotheses, no model fit");
}

void applyEvalFlags(const EvalFlags& flags, EvalOptions& options) {
  if (flags.seed >= 0) options.seed = static_cast<std::uint64_t>(flags.seed);
  options.localizer.canny.backend = parseCannyBackend(flags.canny);
  parseCannyThresholds(flags.canny_thresholds, options.localizer.canny);
  options.mask_path = flags.mask;
  options.gl = glBackendOption(flags.gl);
  options.localizer.model_fit = !flags.paper_only;
}

int runCli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
           std::ostream& err) {
  // OpenCV's own warnings (imread's "can't open/read file") would come before the one line
  // that says what is wrong, and in words that name no option.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{
      "omnipitch: RoboCup MSL omnidirectional-camera simulator, localizer and test harness"};
  app.name("omnipitch");
  app.require_subcommand(1);
  app.set_version_flag("--version", versionText());
  const CliIo io{in, out, err};
  CliAction action;
  addMirrorCommands(app, io, action);
  addRenderCommand(app, io, action);
  addTwinCommand(app, io, action);
  addLocalizeCommand(app, io, action);
  addTrackCommand(app, io, action);
  addOdometryNoiseCommand(app, io, action);
  addEvalCommands(app, io, action);
  addSweepCommands(app, io, action);
  addCalibCommands(app, io, action);

  // CLI11 answers a misspelt command with "A subcommand is required", which names nothing.
  std::string known;
  bool is_command = false;
  for (const CLI::App* c : app.get_subcommands({})) {
    known += (known.empty() ? "" : ", ") + c->get_name();
    is_command = is_command || (!args.empty() && c->get_name() == args.front());
  }
  if (!args.empty() && !args.front().empty() && args.front()[0] != '-' && !is_command) {
    err << "unknown command '" << args.front() << "'; the commands: " << known << "\n"
        << "Run with --help for more information.\n";
    return kExitUsage;
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 wants them reversed
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitUsage;
  }
  if (!action) {
    err << "omnipitch: nothing to do; see --help\n";
    return kExitUsage;
  }
  try {
    return action();
  } catch (...) {
    return reportError(std::current_exception(), err);
  }
}

int reportError(std::exception_ptr error, std::ostream& err) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    err << "omnipitch: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::filesystem::filesystem_error& e) {  // names the path the system refused
    err << "omnipitch: " << e.what() << "\n";
    return kExitFailure;
  } catch (const UsageError& e) {
    err << "omnipitch: " << e.what() << "\nRun with --help for more information.\n";
    return kExitUsage;
  } catch (const std::exception& e) {  // InternalError, and whatever was not thrown on purpose
    err << "omnipitch: internal error: " << e.what() << "\n" << kReportBug;
  } catch (...) {
    err << "omnipitch: internal error: an exception that is not a std::exception\n" << kReportBug;
  }
  return kExitInternal;
}

}  // namespace omnipitch
