// The CSV reader's edges: a spreadsheet's byte order mark, quoted cells; flag lists that
// keep their empty items so that they can be refused.

#include "omnipitch/common/csv.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("a CSV file with a UTF-8 byte order mark reads as the same file without it") {
  const auto dir = test::scratchDir("csv_bom");
  const std::string body = "frame,\"x,m\"\r\n1,\"2\"\"\"\r\n\r\n3,4\n";
  std::ofstream((dir / "plain.csv").string(), std::ios::binary) << body;
  std::ofstream((dir / "bom.csv").string(), std::ios::binary) << "\xef\xbb\xbf" + body;
  const CsvFile plain = readCsv((dir / "plain.csv").string()),
                bom = readCsv((dir / "bom.csv").string());
  CHECK(plain.header == std::vector<std::string>{"frame", "x,m"});
  CHECK(bom.header == plain.header);
  CHECK(bom.column("frame") == 0);
  REQUIRE(bom.rows.size() == 2);
  CHECK(bom.rows[0].cells == std::vector<std::string>{"1", "2\""});
  CHECK(bom.rows[1].line == 4);
  // Only at the start of the first line.
  std::string line = "a\xef\xbb\xbf";
  dropByteOrderMark(line);
  CHECK(line == "a\xef\xbb\xbf");
}

TEST_CASE("a flag's list keeps its empty items") {
  CHECK(splitList("center,radial") == std::vector<std::string>{"center", "radial"});
  CHECK(splitList("center,") == std::vector<std::string>{"center", ""});
  CHECK(splitList("a,,b") == std::vector<std::string>{"a", "", "b"});
  CHECK(splitList("") == std::vector<std::string>{""});
}
