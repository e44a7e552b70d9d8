// A sweep killed mid-run (SIGKILL, as a Slurm time limit ends a task) keeps the points it
// finished; --resume runs the rest, and the result equals an uninterrupted run.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "subprocess.hpp"
#include "sweep_compare.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using namespace omnipitch::test;

namespace {

// The points a folder's points.json lists (0 while it is not there yet).
std::size_t pointsIn(const fs::path& dir) {
  const std::string text = slurp(dir / "points.json");
  if (text.empty()) return 0;
  return nlohmann::json::parse(text).size();  // written atomically: never half a file
}

}  // namespace

TEST_CASE("a sweep killed mid-run resumes where it stopped and equals an uninterrupted run") {
  const fs::path dir = scratchDir("sweep_killed");
  const std::vector<std::string> sweep = {
      "sweep", sourcePath("scenes/lab6x4.json"), "--param", "calib.degree=5:8:4", "--frames", "3"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = sweep;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const Outcome whole = runBinary(with({"--out", "whole"}), dir, "");
  INFO(whole.err);
  REQUIRE(whole.code == 0);

  // Killed once the first point is written.
  const Running run = startBinary(with({"--out", "killed"}), dir);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kHangSeconds);
  while (pointsIn(dir / "killed") == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(run.pid, SIGKILL);
  const Outcome killed = finishBinary(run);
  REQUIRE(killed.code == 128 + SIGKILL);
  const std::size_t kept = pointsIn(dir / "killed");
  REQUIRE(kept >= 1);
  REQUIRE(kept < 4);
  const nlohmann::json before = nlohmann::json::parse(slurp(dir / "killed" / "points.json"));

  const Outcome resumed = runBinary(with({"--out", "killed", "--resume"}), dir, "");
  INFO(resumed.err);
  REQUIRE(resumed.code == 0);
  CHECK_THAT(resumed.err,
             Catch::Contains("resuming") &&
                 Catch::Contains(std::to_string(kept) + " of the shard's 4 points done"));
  const nlohmann::json after = nlohmann::json::parse(slurp(dir / "killed" / "points.json"));
  REQUIRE(after.size() == 4);
  // The points finished before the kill are kept as they were, timing and all.
  for (std::size_t i = 0; i < kept; ++i) CHECK(after[i] == before[i]);
  const std::string a = withoutTiming(slurp(dir / "whole" / "sweep.csv"));
  CHECK(a.size() > 200);
  CHECK(withoutTiming(slurp(dir / "killed" / "sweep.csv")) == a);
}
