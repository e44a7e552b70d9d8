#pragma once
// Private: how the subcommand files plug into the CLI.

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

namespace omnipitch {

struct CliIo {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

/// A subcommand's work, chosen while parsing and run after it; returns the exit code.
/// Throwing std::exception is a failure (exit 1) whose message is printed.
using CliAction = std::function<int()>;

void addMirrorCommands(CLI::App& app, const CliIo& io, CliAction& action);
void addRenderCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addLocalizeCommand(CLI::App& app, const CliIo& io, CliAction& action);
void addEvalCommands(CLI::App& app, const CliIo& io, CliAction& action);
void addSweepCommands(CLI::App& app, const CliIo& io, CliAction& action);
void addCalibCommands(CLI::App& app, const CliIo& io, CliAction& action);

}  // namespace omnipitch
