#include "omnipitch/common/file_io.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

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

TEST_CASE("atomic write refuses a path that is not a regular file") {
  const fs::path dir = omnipitch::test::scratchDir("atomic_not_regular");
  fs::create_directories(dir / "sub");
  CHECK_THROWS_WITH(omnipitch::writeFileAtomically((dir / "sub").string(), "x"),
                    Catch::Contains("is not a regular file"));
  CHECK(fs::is_directory(dir / "sub"));
  CHECK_THROWS_WITH(omnipitch::writeFileAtomically("/dev/null", "x"),
                    Catch::Contains("/dev/null: exists and is not a regular file"));
}

TEST_CASE("an output folder goes when its run fails, stays when kept, and has one run at a time") {
  const fs::path dir = omnipitch::test::scratchDir("output_folder");
  const fs::path out = dir / "run";
  try {
    omnipitch::OutputFolder folder(out.string(), true);
    omnipitch::writeFileAtomically((out / "part.txt").string(), "half");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(out));  // it made the folder: it takes it away
  {
    omnipitch::OutputFolder folder(out.string(), true);
    CHECK(fs::exists(out / omnipitch::OutputFolder::kLockFileName));
    // A second run on the same folder, while the first holds it.
    CHECK_THROWS_WITH(omnipitch::OutputFolder(out.string(), true),
                      Catch::Contains("in use by another run"));
    CHECK(fs::exists(out));  // the refused run does not take the first one's folder
    omnipitch::writeFileAtomically((out / "done.txt").string(), "whole");
    folder.keep();
  }
  CHECK(slurp(out / "done.txt") == "whole");
  CHECK_FALSE(fs::exists(out / omnipitch::OutputFolder::kLockFileName));
  {
    // A folder that was there before is left, whatever happens to the run.
    omnipitch::OutputFolder again(out.string(), true);
  }
  CHECK(fs::exists(out / "done.txt"));
  omnipitch::writeFileAtomically((dir / "file").string(), "x");
  CHECK_THROWS_WITH(omnipitch::OutputFolder((dir / "file").string()),
                    Catch::Contains("exists and is not a folder"));
}

TEST_CASE("a file's digest is 64-bit FNV-1a of its bytes") {
  const fs::path dir = omnipitch::test::scratchDir("file_digest");
  // The published FNV-1a test vectors, and a file longer than the read buffer.
  const std::vector<std::pair<std::string, std::string>> vectors = {
      {"", "cbf29ce484222325"}, {"a", "af63dc4c8601ec8c"}, {"foobar", "85944171f73967e8"}};
  for (const auto& [content, digest] : vectors) {
    omnipitch::writeFileAtomically((dir / "f").string(), content);
    CHECK(omnipitch::fileDigest((dir / "f").string()) == digest);
  }
  const std::string big(200000, 'x');
  omnipitch::writeFileAtomically((dir / "big").string(), big);
  const std::string d = omnipitch::fileDigest((dir / "big").string());
  omnipitch::writeFileAtomically((dir / "big").string(), big.substr(0, big.size() - 1) + "y");
  CHECK(omnipitch::fileDigest((dir / "big").string()) != d);
  CHECK_THROWS_WITH(omnipitch::fileDigest((dir / "missing").string()), Catch::Contains("missing"));
}
