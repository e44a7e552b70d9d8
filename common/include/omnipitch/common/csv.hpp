#pragma once
// CSV, read and written one way everywhere: the files omnipitch takes from other programs
// (sensor readings, another localizer's poses, radial samples) and the cells it writes.
// RFC 4180 cells (quotes, doubled quotes); messages name the file, the line and the column.

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace omnipitch {

/// A CSV file read whole: its header and its rows of cells, every number through
/// parseNumber.
struct CsvFile {
  std::string path;
  std::vector<std::string> header;
  std::map<std::string, std::size_t> columns;  // index by name
  struct Row {
    int line = 0;  // in the file, 1 being the header
    std::vector<std::string> cells;
  };
  std::vector<Row> rows;  // blank lines left out

  /// The index of column `name`; throws naming the file when the header lacks it.
  std::size_t column(const std::string& name) const;
  /// "<path>: line N".
  std::string where(int line) const;
  /// A finite number, or an error naming the line and the column.
  double number(int line, const std::string& cell, const std::string& column) const;
};

/// Throws InputError for a file that cannot be read or has no header. A UTF-8 byte order
/// mark before the header (what a spreadsheet's "CSV UTF-8" writes) is read past.
CsvFile readCsv(const std::string& path);

/// Removes a UTF-8 byte order mark (EF BB BF) from the start of a file's first line.
void dropByteOrderMark(std::string& first_line);

/// `text` split at its commas, every item kept: "a,,b" and "a," hold an empty one, which a
/// flag's list refuses rather than reads past.
std::vector<std::string> splitList(const std::string& text);

/// `text` as one CSV field: quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text);

}  // namespace omnipitch
