#include "omnipitch/common/csv.hpp"

#include <cmath>
#include <fstream>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

std::size_t CsvFile::column(const std::string& name) const {
  const auto it = columns.find(name);
  if (it == columns.end()) throw InputError(path + ": line 1: the header has no column " + name);
  return it->second;
}

std::string CsvFile::where(int line) const { return path + ": line " + std::to_string(line); }

double CsvFile::number(int line, const std::string& cell, const std::string& column) const {
  const std::optional<double> v = parseNumber(cell);
  if (!v)
    throw InputError(where(line) + ": column " + column + ": expected a number, got '" + cell +
                     "'");
  return *v;
}

CsvFile readCsv(const std::string& path) {
  std::ifstream in = openInputFile(path);
  CsvFile f;
  f.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty file, expected a header");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  dropByteOrderMark(line);
  f.header = splitCsv(line);
  for (std::size_t i = 0; i < f.header.size(); ++i) f.columns[f.header[i]] = i;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    f.rows.push_back({n, splitCsv(line)});
  }
  return f;
}

void dropByteOrderMark(std::string& first_line) {
  if (first_line.rfind("\xef\xbb\xbf", 0) == 0) first_line.erase(0, 3);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items(1);
  for (const char c : text) {
    if (c == ',') {
      items.emplace_back();
    } else {
      items.back() += c;
    }
  }
  return items;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace omnipitch
