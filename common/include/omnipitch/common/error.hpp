#pragma once
// The errors omnipitch throws on purpose, one family with three kinds (Drake's
// DRAKE_THROW_UNLESS for input against DRAKE_DEMAND for invariants):
//
//   kind        class          what it means                                 CLI exit
//   input       InputError     a file, a value, data or the system refuses:  1
//                              names which (file, field, value) and what
//                              was expected
//   usage       UsageError     the call itself cannot work: options that     2
//                              contradict each other, a missing argument
//   internal    InternalError  a broken invariant inside omnipitch: a bug,   3
//                              to be reported
//
// Anything else that escapes (std::out_of_range, std::bad_alloc, cv::Exception, ...) was not
// thrown on purpose and is treated as internal too: the CLI never shows it as a bad file.
// "Nothing found" (no pose, no circle) is a normal result, never an exception.

#include <stdexcept>
#include <string>

namespace omnipitch {

enum class ErrorKind { kInput, kUsage, kInternal };

/// The base of every error omnipitch throws on purpose; catch it to tell them from bugs.
class Error : public std::runtime_error {
 public:
  ErrorKind kind() const { return kind_; }

 protected:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}

 private:
  ErrorKind kind_;
};

/// Bad input or data: a file that cannot be read or written, a field or value out of its
/// range, data that do not fit together. The message names the file, the field or the
/// option, the value, and what was expected.
class InputError : public Error {
 public:
  explicit InputError(const std::string& what) : Error(ErrorKind::kInput, what) {}
};

/// A call that cannot work the way it is made (options that exclude each other, a
/// required argument missing): the command line's exit 2.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& what) : Error(ErrorKind::kUsage, what) {}
};

/// A broken invariant inside omnipitch: a bug, never the user's input.
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& what) : Error(ErrorKind::kInternal, what) {}
};

/// Throws InternalError naming the invariant and where it broke; live in every build (a
/// release build is where the bug shows).
[[noreturn]] void failInvariant(const char* condition, const char* file, int line);

}  // namespace omnipitch

/// OMNIPITCH_DEMAND(cond): an invariant of omnipitch's own code; throws InternalError when
/// it does not hold. For input, throw InputError with a message instead.
#define OMNIPITCH_DEMAND(condition) \
  ((condition) ? static_cast<void>(0) : ::omnipitch::failInvariant(#condition, __FILE__, __LINE__))
