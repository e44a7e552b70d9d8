#pragma once
// Strict reading of JSON spec files: every key is either read or reported as unknown, and
// every error names the file, the dotted field path and what was expected.

#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "omnipitch/common/error.hpp"

namespace omnipitch {

/// A spec file that cannot be used. The message names the file and the field.
class SpecError : public InputError {
 public:
  using InputError::InputError;
};

/// Runs `spec.check()` and turns its InputError into a SpecError that names
/// `source`: how every spec loader reports a value that is out of range.
template <typename Spec>
void checkSpec(const Spec& spec, const std::string& source) {
  try {
    spec.check();
  } catch (const SpecError&) {
    throw;  // names its file already
  } catch (const InputError& e) {
    throw SpecError(source + ": " + e.what());
  }
}

/// The whole of `text` as a finite number ("1e3", "-0.5"); none for "", "nan", "inf",
/// "1.5x" or a number too large for a double. What every number typed on a command line
/// or read from a CSV cell goes through.
std::optional<double> parseNumber(const std::string& text);

/// Parses a JSON file; throws SpecError naming the file (and the parse position) on failure.
nlohmann::json readJsonFile(const std::string& path);

/// Reads the members of one JSON object and remembers which were read, so that `finish()`
/// can reject the keys nobody asked for (a misspelt key is an error, not a silent default).
class JsonObjectReader {
 public:
  /// `source` names the file (or other origin) in messages; `path` is the object's dotted
  /// path inside it ("" for the root).
  JsonObjectReader(const nlohmann::json& object, std::string source, std::string path = "");
  /// The reader keeps a reference to `object`: a temporary would dangle.
  JsonObjectReader(nlohmann::json&& object, std::string source, std::string path = "") = delete;

  bool has(const std::string& key) const;

  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  int integer(const std::string& key);
  int integer(const std::string& key, int fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  std::vector<double> numbers(const std::string& key);
  JsonObjectReader object(const std::string& key);
  /// The value as it is (marked as read), for shapes the typed getters do not cover.
  const nlohmann::json& raw(const std::string& key);

  /// Throws SpecError for the first key that was never read.
  void finish() const;

  /// "file: field 'path.key'" — the prefix of every message about `key`.
  std::string where(const std::string& key) const;
  /// Throws SpecError "<where(key)>: <what>".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const nlohmann::json& require(const std::string& key);

  const nlohmann::json& object_;
  std::string source_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace omnipitch
