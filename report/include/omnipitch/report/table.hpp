#pragma once
// Tables written as CSV and as JSON from one list of columns, so that the two never
// disagree: a column is declared once, with its name and how a row gives its cell.
//
// CSV follows RFC 4180: a header line, then one line per row; a cell holding a comma, a
// quote or a line break is quoted, its quotes doubled. An empty cell (no value) is empty in
// CSV and null in JSON. A JSON row is an object whose keys are the CSV's column names; its
// numbers keep full precision, the CSV prints each with the column's decimals.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "omnipitch/common/csv.hpp"

namespace omnipitch {

/// One cell: nothing, a number printed with fixed decimals, a whole number, a flag (1/0 in
/// CSV, true/false in JSON) or text.
class Cell {
 public:
  Cell() = default;
  /// A number; NaN and infinities are no value.
  Cell(double value, int decimals);
  static Cell whole(std::int64_t value);
  static Cell flag(bool value);
  static Cell text(std::string value);

  bool empty() const { return std::holds_alternative<std::monostate>(value_); }
  std::string csv() const;
  nlohmann::json json() const;

 private:
  struct Number {
    double value;
    int decimals;
  };
  struct Flag {
    bool value;
  };
  std::variant<std::monostate, Number, std::int64_t, Flag, std::string> value_;
};

/// How a table is written: CSV (a header line, then a line per row) or JSON lines (one
/// object per row, no header).
enum class TableFormat { kCsv, kJsonLines };

/// A column of a table of `Row`s.
template <class Row>
struct Column {
  std::string name;
  std::function<Cell(const Row&)> cell;
};

template <class Row>
class Table {
 public:
  explicit Table(std::vector<Column<Row>> columns) : columns_(std::move(columns)) {}

  const std::vector<Column<Row>>& columns() const { return columns_; }

  std::string csvHeader() const {
    std::string s;
    for (std::size_t i = 0; i < columns_.size(); ++i)
      s += (i ? "," : "") + csvField(columns_[i].name);
    return s + "\n";
  }
  std::string csvRow(const Row& row) const {
    std::string s;
    for (std::size_t i = 0; i < columns_.size(); ++i)
      s += (i ? "," : "") + columns_[i].cell(row).csv();
    return s + "\n";
  }
  std::string csv(const std::vector<Row>& rows) const {
    std::string s = csvHeader();
    for (const Row& r : rows) s += csvRow(r);
    return s;
  }
  /// What a stream in `format` starts with: the CSV header, or nothing.
  std::string header(TableFormat format) const {
    return format == TableFormat::kCsv ? csvHeader() : std::string();
  }
  /// One row in `format`, its line end included.
  std::string line(const Row& row, TableFormat format) const {
    return format == TableFormat::kCsv ? csvRow(row) : jsonRow(row).dump() + "\n";
  }
  nlohmann::json jsonRow(const Row& row) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Column<Row>& c : columns_) j[c.name] = c.cell(row).json();
    return j;
  }

 private:
  std::vector<Column<Row>> columns_;
};

}  // namespace omnipitch
