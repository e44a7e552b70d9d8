// The same scene and seed give the same bytes in two processes of their own (nothing of
// one run, an address or a thread's timing, reaches the output).

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "subprocess.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using namespace omnipitch::test;

TEST_CASE("two processes render the same bytes and evaluate the same frames") {
  const fs::path dir = scratchDir("two_processes");
  const std::string scene = sourcePath("scenes/lab6x4.json");
  for (const char* run : {"a", "b"}) {
    fs::create_directories(dir / run);
    const Outcome render =
        runBinary({"render", scene, "--out", "frames", "--frames", "2"}, dir / run, "");
    INFO(render.err);
    REQUIRE(render.code == 0);
    const Outcome eval =
        runBinary({"eval", scene, "--out", "eval", "--frames", "4"}, dir / run, "");
    INFO(eval.err);
    REQUIRE(eval.code == 0);
  }
  for (const char* file : {"frames/frame_000000.png", "frames/frame_000001.png",
                           "frames/mask_000001.png", "frames/truth.csv"}) {
    INFO(file);
    const std::string a = slurp(dir / "a" / file), b = slurp(dir / "b" / file);
    CHECK(a.size() > 0);
    CHECK(a == b);
  }
  // frames.csv holds the time of every stage; every other column must agree.
  const auto without_times = [](const std::string& csv) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      rows.emplace_back();
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(cell);
    }
    std::vector<std::vector<std::string>> kept(rows.size());
    for (std::size_t c = 0; !rows.empty() && c < rows[0].size(); ++c) {
      const std::string& name = rows[0][c];
      if (name.size() > 3 && name.compare(name.size() - 3, 3, "_ms") == 0) continue;
      for (std::size_t r = 0; r < rows.size(); ++r)
        kept[r].push_back(c < rows[r].size() ? rows[r][c] : "");
    }
    return kept;
  };
  const auto a_rows = without_times(slurp(dir / "a" / "eval" / "frames.csv"));
  REQUIRE(a_rows.size() == 5);  // the header and 4 frames
  CHECK(a_rows == without_times(slurp(dir / "b" / "eval" / "frames.csv")));
}
