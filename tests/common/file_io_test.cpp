#include "omnipitch/common/file_io.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("atomic write replaces the file whole and leaves no temporary behind") {
  const fs::path dir = omnipitch::test::scratchDir("file_io");
  const fs::path path = dir / "out.json";
  omnipitch::writeFileAtomically(path.string(), "first\n");
  omnipitch::writeFileAtomically(path.string(), "second\n");
  CHECK(slurp(path) == "second\n");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("atomic write into a missing folder fails with the path and writes nothing") {
  const fs::path dir = omnipitch::test::scratchDir("file_io_missing");
  const fs::path path = dir / "no" / "such" / "out.json";
  REQUIRE_THROWS_WITH(omnipitch::writeFileAtomically(path.string(), "x"),
                      Catch::Matchers::Contains(path.string()));
  CHECK_FALSE(fs::exists(path));
}
