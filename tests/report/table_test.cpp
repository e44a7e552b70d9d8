#include "omnipitch/report/table.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace omnipitch {
namespace {

struct Row {
  std::string name;
  double value;
  bool ok;
};

const Table<Row>& table() {
  static const Table<Row> t({
      {"name", [](const Row& r) { return Cell::text(r.name); }},
      {"value_m", [](const Row& r) { return Cell(r.value, 3); }},
      {"ok", [](const Row& r) { return Cell::flag(r.ok); }},
      {"count", [](const Row&) { return Cell::whole(-7); }},
      {"none", [](const Row&) { return Cell(); }},
  });
  return t;
}

}  // namespace

TEST_CASE("a table writes CSV and JSON from one list of columns") {
  CHECK(table().csvHeader() == "name,value_m,ok,count,none\n");
  const Row plain{"a.png", 1.23456, true};
  CHECK(table().csvRow(plain) == "a.png,1.235,1,-7,\n");
  const nlohmann::json j = table().jsonRow(plain);
  CHECK(j["name"] == "a.png");
  CHECK(j["value_m"].get<double>() == 1.23456);  // JSON keeps full precision
  CHECK(j["ok"] == true);
  CHECK(j["count"] == -7);
  CHECK(j["none"].is_null());
  CHECK(j.size() == table().columns().size());
  CHECK(table().header(TableFormat::kCsv) == "name,value_m,ok,count,none\n");
  CHECK(table().header(TableFormat::kJsonLines).empty());
  CHECK(table().line(plain, TableFormat::kJsonLines) == j.dump() + "\n");
}

TEST_CASE("CSV cells with a comma, a quote or a line break are quoted (RFC 4180)") {
  CHECK(csvField("plain") == "plain");
  CHECK(csvField("a,b") == "\"a,b\"");
  CHECK(csvField("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csvField("two\nlines") == "\"two\nlines\"");
  const Row odd{"frame,1.png", std::numeric_limits<double>::quiet_NaN(), false};
  CHECK(table().csvRow(odd) == "\"frame,1.png\",,0,-7,\n");  // NaN: no value
  CHECK(table().jsonRow(odd)["value_m"].is_null());
  CHECK(Cell(INFINITY, 2).empty());
}

}  // namespace omnipitch
