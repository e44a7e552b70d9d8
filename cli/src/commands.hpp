#pragma once
// Private: how the subcommand files plug into the CLI.

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "omnipitch/harness/evaluation.hpp"
#include "omnipitch/localizer/edge_detector.hpp"
#include "omnipitch/sim/gl_context.hpp"

namespace omnipitch {

struct CliIo {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

/// A subcommand's work, chosen while parsing and run after it; returns the exit code.
/// Throwing std::exception is a failure (exit 1) whose message is printed.
using CliAction = std::function<int()>;

/// The frames at `paths` as BGR images of one size; throws InputError naming the one that
/// cannot be read or has another size.
std::vector<cv::Mat> readFrames(const std::vector<std::string>& paths);

/// `--canny-thresholds`: "LOW,HIGH" (grey levels) or "auto" (from each frame's median
/// gradient) into `canny`; "" leaves it as it is. Throws InputError.
void parseCannyThresholds(const std::string& text, CannyOptions& canny);

/// "WIDTHxHEIGHT" (pixels, 1 .. kMaxImageSidePx each) as (width, height); throws
/// InputError naming `flag`.
Eigen::Vector2i parseImageSize(const std::string& flag, const std::string& text);

/// A CLI11 check made of a parser that throws std::exception: a value it refuses is a usage
/// error with its message.
CLI::Validator checkedBy(std::function<void(const std::string&)> parse, const std::string& name);

/// A number flag's check: the whole text a finite number within [lo, hi]. CLI11's
/// PositiveNumber and Range let NaN through (every comparison with it is false).
CLI::Validator finiteIn(double lo, double hi);
/// The same within (0, hi].
CLI::Validator positiveUpTo(double hi);
/// A count flag's check (--frames): a whole number from `lo` to INT_MAX. (CLI11's
/// PositiveNumber answered 0 with "Value 0 not in range 0.000000 to" and DBL_MAX's 309
/// digits.)
CLI::Validator wholeNumberFrom(int lo);

/// Adds `--canny-thresholds` to `cmd`, into `text`; a value parseCannyThresholds refuses is
/// a usage error.
CLI::Option* addCannyThresholdsOption(CLI::App* cmd, std::string& text);

/// Adds `--gl osmesa|egl|auto` (the renderer's OpenGL backend) to `cmd`, into `text`.
CLI::Option* addGlOption(CLI::App* cmd, std::string& text);

/// --force: write into an output folder that holds another command's results (OutputFolder).
CLI::Option* addForceFlag(CLI::App* cmd, bool& force);
/// What `--gl` asks for: a backend, or nullopt for the default ("auto" or not given).
std::optional<GlBackend> glBackendOption(const std::string& text);

/// The flags `eval` and `sweep` share: how the frames are rendered and localized.
struct EvalFlags {
  std::int64_t seed = -1;  // -1: the scene's
  std::string canny = "cpu", canny_thresholds, mask, gl;
  bool paper_only = false;
};
/// Adds --seed, --canny, --canny-thresholds, --gl, --mask and --paper-only to `cmd`.
void addEvalFlags(CLI::App* cmd, EvalFlags& flags);
/// `flags` set into `options` (parsed: the values were checked while parsing).
void applyEvalFlags(const EvalFlags& flags, EvalOptions& options);

void addMirrorCommands(CLI::App& app, const CliIo& io, CliAction& action);
void addRenderCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addTwinCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addLocalizeCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addTrackCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addOdometryNoiseCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addEvalCommands(CLI::App& app, const CliIo& io, CliAction& action);
void addSweepCommands(CLI::App& app, const CliIo& io, CliAction& action);
void addCalibCommands(CLI::App& app, const CliIo& io, CliAction& action);
/// `calib refine`, under `calib` (refine_command.cpp).
void addCalibRefineCommand(CLI::App* calib, const CliIo& io, CliAction& action);
void addCalibBootstrapCommand(CLI::App* calib, const CliIo& io, CliAction& action);

}  // namespace omnipitch
