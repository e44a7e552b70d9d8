#include "omnipitch/harness/cli.hpp"

#include <algorithm>
#include <exception>
#include <ostream>

#include "commands.hpp"

namespace omnipitch {

int runCli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
           std::ostream& err) {
  CLI::App app{
      "omnipitch: RoboCup MSL omnidirectional-camera simulator, localizer and test harness"};
  app.name("omnipitch");
  app.require_subcommand(1);
  const CliIo io{in, out, err};
  CliAction action;
  addMirrorCommands(app, io, action);
  addRenderCommand(app, io, action);
  addLocalizeCommand(app, io, action);
  addEvalCommands(app, io, action);
  addSweepCommands(app, io, action);
  addCalibCommands(app, io, action);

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
