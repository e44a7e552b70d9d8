#include "omnipitch/common/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "omnipitch/common/file_io.hpp"

namespace omnipitch {

std::optional<double> parseNumber(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;  // not a number, or out of a double's range
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

namespace {

// Where byte `byte` (1-based, as the parser counts) of `text` is, as "line L, column C".
std::string textPosition(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in = openInputFile(path);
  std::ostringstream read;
  read << in.rdbuf();
  const std::string text = read.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // The parser's own words name its grammar's states; these name what a user sees.
    const std::size_t byte = e.byte;
    const std::string what = byte > text.size()
                                 ? "the text ends before the JSON does"
                                 : "unexpected '" + std::string(1, text[byte - 1]) + "'";
    throw SpecError(path + ": malformed JSON at " + textPosition(text, byte) + ": " + what);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number too large for a double (1e999), which the parser quotes.
    const std::string message = e.what();
    const std::size_t open = message.find('\''), close = message.rfind('\'');
    const std::string number =
        open != std::string::npos && close > open ? message.substr(open + 1, close - open - 1) : "";
    throw SpecError(path + ": malformed JSON: the number " + number +
                    " lies beyond a double's range (about 1.8e308)");
  }
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& object, std::string source,
                                   std::string path)
    : object_(object), source_(std::move(source)), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw SpecError(source_ + ": " +
                    (path_.empty() ? std::string("the document") : "field '" + path_ + "'") +
                    " must be a JSON object, got " + object_.type_name());
  }
}

bool JsonObjectReader::has(const std::string& key) const { return object_.contains(key); }

std::string JsonObjectReader::where(const std::string& key) const {
  return source_ + ": field '" + (path_.empty() ? key : path_ + "." + key) + "'";
}

void JsonObjectReader::fail(const std::string& key, const std::string& what) const {
  throw SpecError(where(key) + ": " + what);
}

const nlohmann::json& JsonObjectReader::require(const std::string& key) {
  read_.insert(key);
  auto it = object_.find(key);
  if (it == object_.end()) fail(key, "missing");
  return *it;
}

double JsonObjectReader::number(const std::string& key) {
  const nlohmann::json& v = require(key);
  if (!v.is_number()) fail(key, std::string("expected a number, got ") + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "expected a finite number");
  return x;
}

double JsonObjectReader::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : (read_.insert(key), fallback);
}

int JsonObjectReader::integer(const std::string& key) {
  const nlohmann::json& v = require(key);
  if (!v.is_number_integer()) fail(key, std::string("expected an integer, got ") + v.dump());
  const auto x = v.get<long long>();
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
    fail(key, "integer out of range: " + v.dump());
  }
  return static_cast<int>(x);
}

int JsonObjectReader::integer(const std::string& key, int fallback) {
  return has(key) ? integer(key) : (read_.insert(key), fallback);
}

std::string JsonObjectReader::string(const std::string& key) {
  const nlohmann::json& v = require(key);
  if (!v.is_string()) fail(key, std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

std::string JsonObjectReader::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : (read_.insert(key), fallback);
}

std::vector<double> JsonObjectReader::numbers(const std::string& key) {
  const nlohmann::json& v = require(key);
  if (!v.is_array()) fail(key, std::string("expected an array of numbers, got ") + v.type_name());
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      fail(key, "element " + std::to_string(i) + " is not a finite number: " + v[i].dump());
    }
    out.push_back(v[i].get<double>());
  }
  return out;
}

JsonObjectReader JsonObjectReader::object(const std::string& key) {
  const nlohmann::json& v = require(key);
  if (!v.is_object()) fail(key, std::string("expected an object, got ") + v.type_name());
  return JsonObjectReader(v, source_, path_.empty() ? key : path_ + "." + key);
}

const nlohmann::json& JsonObjectReader::raw(const std::string& key) { return require(key); }

void JsonObjectReader::finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (read_.count(it.key()) == 0) fail(it.key(), "unknown key");
  }
}

}  // namespace omnipitch
