#include "omnipitch/cli/cli.hpp"

#include <fmt/format.h>
#include <opencv2/core/utils/logger.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/version.hpp"

namespace omnipitch {

namespace {

const char* const kCannyThresholdsHelp =
    "Canny's hysteresis thresholds: LOW,HIGH on the gradient in grey levels (default 40,100), "
    "or auto: from each frame's median gradient in the search mask (dim or unevenly lit frames)";

}  // namespace

void parseCannyThresholds(const std::string& text, CannyOptions& canny) {
  if (text.empty()) return;
  if (text == "auto") {
    canny.thresholds_from_image = true;
    return;
  }
  std::istringstream s(text);
  char comma = 0;
  if (!(s >> canny.low_threshold >> comma >> canny.high_threshold) || comma != ',' || !s.eof())
    throw std::invalid_argument("'" + text + "': expected LOW,HIGH (grey levels) or auto");
  canny.thresholds_from_image = false;
  canny.check();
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
        if (!parsed) throw std::invalid_argument("'" + text + "': expected a finite number");
        const double v = *parsed;
        if (v < lo || v > hi || (open_below && v == lo))
          throw std::invalid_argument("'" + text + "': expected a number in " + name);
      },
      "NUMBER in " + name);
}

}  // namespace

CLI::Validator finiteIn(double lo, double hi) { return finiteNumber(lo, hi, false); }
CLI::Validator positiveUpTo(double hi) { return finiteNumber(0, hi, true); }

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

std::optional<GlBackend> glBackendOption(const std::string& text) {
  return text.empty() ? std::nullopt : parseGlBackend(text, "--gl");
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
  addLocalizeCommand(app, io, action);
  addTrackCommand(app, io, action);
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
  } catch (const std::exception& e) {
    err << "omnipitch: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace omnipitch
