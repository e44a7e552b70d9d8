#pragma once
// Where tests find the shipped data and put their scratch files.

#include <cstdlib>
#include <filesystem>
#include <string>

namespace omnipitch::test {

inline std::string sourcePath(const std::string& relative) {
  return std::string(OMNIPITCH_SOURCE_DIR) + "/" + relative;
}

/// A fresh, empty scratch folder for one test, under the build tree.
inline std::filesystem::path scratchDir(const std::string& name) {
  const char* base = std::getenv("OMNIPITCH_TEST_TMP");
  std::filesystem::path dir = std::filesystem::path(base ? base : "/tmp/omnipitch_test") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace omnipitch::test
