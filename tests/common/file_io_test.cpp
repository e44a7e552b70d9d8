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
    omnipitch::OutputFolder folder(out.string(), {"render"});
    omnipitch::writeFileAtomically((out / "part.txt").string(), "half");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(out));  // it made the folder: it takes it away
  {
    omnipitch::OutputFolder folder(out.string(), {"render"});
    CHECK(fs::exists(out / omnipitch::OutputFolder::kLockFileName));
    // A second run on the same folder, while the first holds it.
    CHECK_THROWS_WITH(omnipitch::OutputFolder(out.string(), {"render"}),
                      Catch::Contains("in use by another run"));
    CHECK(fs::exists(out));  // the refused run does not take the first one's folder
    omnipitch::writeFileAtomically((out / "done.txt").string(), "whole");
    folder.keep();
  }
  CHECK(slurp(out / "done.txt") == "whole");
  CHECK_FALSE(fs::exists(out / omnipitch::OutputFolder::kLockFileName));
  {
    // A folder that was there before is left, whatever happens to the run.
    omnipitch::OutputFolder again(out.string(), {"render"});
  }
  CHECK(fs::exists(out / "done.txt"));
  omnipitch::writeFileAtomically((dir / "file").string(), "x");
  CHECK_THROWS_WITH(omnipitch::OutputFolder((dir / "file").string()),
                    Catch::Contains("exists and is not a folder"));
}

TEST_CASE("an output folder names its command, and another command's is refused unless forced") {
  using omnipitch::FolderClaim;
  using omnipitch::OutputFolder;
  const fs::path dir = omnipitch::test::scratchDir("output_folder_owner");
  const fs::path out = dir / "eval_run";
  {
    OutputFolder folder(out.string(), FolderClaim{"eval"});
    folder.keep();
  }
  CHECK(slurp(out / OutputFolder::kOwnerFileName) == "eval\n");
  CHECK_NOTHROW(OutputFolder(out.string(), FolderClaim{"eval"}));  // the same command again
  CHECK_THROWS_WITH(
      OutputFolder(out.string(), FolderClaim{"render"}),
      Catch::Contains("holds the results of `omnipitch eval`") && Catch::Contains("--force"));
  CHECK(slurp(out / OutputFolder::kOwnerFileName) == "eval\n");  // refused: untouched
  {
    OutputFolder forced(out.string(), FolderClaim{"render", true});
    forced.keep();
  }
  CHECK(slurp(out / OutputFolder::kOwnerFileName) == "render\n");

  // A folder written before owner files: the files that name their command say it.
  const fs::path old = dir / "old_sweep";
  fs::create_directories(old);
  omnipitch::writeFileAtomically((old / "sweep.json").string(), "{}");
  CHECK_THROWS_WITH(OutputFolder(old.string(), FolderClaim{"score"}),
                    Catch::Contains("`omnipitch sweep` or `omnipitch sweep-merge`"));
  CHECK_NOTHROW(OutputFolder(old.string(), FolderClaim{"sweep"}));
  // A folder of the user's own files is no command's.
  const fs::path mine = dir / "mine";
  fs::create_directories(mine);
  omnipitch::writeFileAtomically((mine / "notes.txt").string(), "x");
  CHECK_NOTHROW(OutputFolder(mine.string(), FolderClaim{"render"}));
}

TEST_CASE("system folders are refused as outputs, and checked before anything is made") {
  using omnipitch::systemFolderReason;
  CHECK(systemFolderReason("/", true) == "the filesystem's root");
  CHECK(systemFolderReason("/tmp/..", true) == "the filesystem's root");
  CHECK(systemFolderReason("/tmp/../", false) == "the filesystem's root");
  CHECK(systemFolderReason("/usr/local/share", false) == "in the system's folder /usr");
  CHECK(systemFolderReason("/etc", false) == "in the system's folder /etc");
  CHECK(systemFolderReason("/var/tmp/x", true).empty());
  CHECK(systemFolderReason("/var/lib/x", true) == "in the system's folder /var");
  // A folder directly under the root takes files, but is no command's output folder.
  CHECK(systemFolderReason("/tmp", false).empty());
  CHECK(systemFolderReason("/tmp", true) == "a folder directly under the root");
  const fs::path dir = omnipitch::test::scratchDir("output_folder_system");
  CHECK(systemFolderReason(dir.string(), true).empty());
  CHECK_THROWS_WITH(omnipitch::OutputFolder("/", omnipitch::FolderClaim{"eval"}),
                    Catch::Contains("/: the filesystem's root; not an output folder"));
}

TEST_CASE("an output file is checked before any work: its folder, its kind, other outputs") {
  using omnipitch::checkOutputFile;
  using omnipitch::FileKind;
  const fs::path dir = omnipitch::test::scratchDir("output_file_check");
  const std::string json = (dir / "c.json").string(), png = (dir / "f.png").string();
  CHECK_NOTHROW(checkOutputFile(json, FileKind::kJson, "--out"));  // nothing there yet
  omnipitch::writeFileAtomically(json, "  {\"a\": 1}");
  CHECK_NOTHROW(checkOutputFile(json, FileKind::kJson, "--out"));  // a JSON file: replaced
  omnipitch::writeFileAtomically(png, "\x89PNG\r\n\x1a\n....");
  CHECK_NOTHROW(checkOutputFile(png, FileKind::kPng, "--out"));
  CHECK_THROWS_WITH(checkOutputFile(png, FileKind::kJson, "--out"),
                    Catch::Contains("--out " + png +
                                    ": exists and holds something other than a "
                                    "JSON file; not replaced"));
  CHECK_THROWS_WITH(checkOutputFile(json, FileKind::kPng, "--out"),
                    Catch::Contains("something other than a PNG image"));
  CHECK_THROWS_WITH(
      checkOutputFile(dir.string(), FileKind::kJson, "--report"),
      Catch::Contains("--report " + dir.string() + ": exists and is not a regular file"));
  CHECK_THROWS_WITH(
      checkOutputFile((dir / "no" / "c.json").string(), FileKind::kJson, "--out"),
      Catch::Contains("cannot write: its folder " + (dir / "no").string() + " does not exist"));
  CHECK_THROWS_WITH(checkOutputFile("/etc/c.json", FileKind::kJson, "--out"),
                    Catch::Contains("its folder is in the system's folder /etc"));
  CHECK_THROWS_WITH(checkOutputFile("/", FileKind::kJson, "--out"),
                    Catch::Contains("exists and is not a regular file"));
  CHECK(fs::exists(json));
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 2);

  using omnipitch::checkDistinctOutputs;
  CHECK_NOTHROW(checkDistinctOutputs({{"--out", json}, {"--report", png}, {"--overlays", ""}}));
  CHECK_THROWS_WITH(
      checkDistinctOutputs({{"--out", json}, {"--report", (dir / "." / "c.json").string()}}),
      Catch::Contains("the same file (or folder) twice"));
  CHECK_THROWS_WITH(checkDistinctOutputs({{"--overlays", dir.string()}, {"--report", json}}),
                    Catch::Contains("one lies inside the other"));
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
