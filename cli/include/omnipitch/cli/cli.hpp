#pragma once
// The `omnipitch` command line. Exit codes: 0 success, 1 failure (bad file, bad input
// data), 2 usage error; each failure prints one message on `err`.

#include <iosfwd>
#include <string>
#include <vector>

namespace omnipitch {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

/// Runs the CLI on `args` (without the program name).
int runCli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
           std::ostream& err);

}  // namespace omnipitch
