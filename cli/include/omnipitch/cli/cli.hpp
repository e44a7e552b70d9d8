#pragma once
// The `omnipitch` command line. Each failure prints one message on `err` and exits with
// the code of its kind (omnipitch/common/error.hpp):
//
//   0  success
//   1  bad input or data (InputError): a file, a field, a value; the message names which.
//      A std::filesystem error (a path the system refuses) is reported the same way.
//   2  usage (UsageError, and what the parser refuses): see --help
//   3  internal error (InternalError, or any exception not thrown on purpose): a bug in
//      omnipitch, with a message asking for a report

#include <exception>
#include <iosfwd>
#include <string>
#include <vector>

namespace omnipitch {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInternal = 3;

/// Runs the CLI on `args` (without the program name).
int runCli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
           std::ostream& err);

/// Prints `error` on `err` as one message of its kind and returns its exit code (the table
/// above): how runCli ends a command that threw.
int reportError(std::exception_ptr error, std::ostream& err);

}  // namespace omnipitch
