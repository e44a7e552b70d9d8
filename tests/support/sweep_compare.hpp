#pragma once
// sweep.csv without its timing columns (sweepTimingColumns()): what two runs of one sweep
// must agree on.

#include <sstream>
#include <string>
#include <vector>

#include "omnipitch/harness/sweep.hpp"

namespace omnipitch::test {

inline std::string withoutTiming(const std::string& csv) {
  std::stringstream in(csv), out;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::stringstream cells(line);
    std::vector<std::string> row;
    for (std::string c; std::getline(cells, c, ',');) row.push_back(c);
    if (keep.empty()) {
      for (const std::string& c : row) {
        bool timing = false;
        for (const std::string& t : sweepTimingColumns()) timing = timing || c == t;
        keep.push_back(!timing);
      }
    }
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i < keep.size() && keep[i]) out << row[i] << ",";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace omnipitch::test
