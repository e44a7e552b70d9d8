#pragma once

#include <fstream>
#include <string>

namespace omnipitch {

/// Writes `content` to `path` whole or not at all: the bytes go to a temporary file in the
/// same folder, which is renamed over `path` only once it is complete. Throws
/// InputError naming the path when any step fails; `path` is then untouched. A
/// `path` that exists and is not a regular file (a folder, a device such as /dev/full) is
/// refused: the rename would put a file in its place.
void writeFileAtomically(const std::string& path, const std::string& content);

/// Opens a file to read; throws SpecError naming it when it is missing, a folder, or
/// cannot be read (a folder opens as a stream that fails at the first read, with a
/// message that names neither the file nor the cause).
std::ifstream openInputFile(const std::string& path);

/// A whole file's bytes; throws SpecError as openInputFile does.
std::string readTextFile(const std::string& path);

/// A file's content as 16 hex digits (64-bit FNV-1a over its bytes): the same bytes give
/// the same digest on every machine. It tells copies apart that should be equal (a sweep's
/// inputs, compared on merge); it is no defence against a forger. Throws SpecError as
/// openInputFile does.
std::string fileDigest(const std::string& path);

/// An output folder that a failed run does not leave behind: created if missing, and
/// removed with what was written into it when the guard goes out of scope before keep()
/// (a folder that existed before is left as it is). With `lock`, the run holds the folder
/// (an flock on its file kLockFileName, removed when the guard goes) and a second run
/// given the same folder is refused rather than interleaved with it. Throws
/// InputError naming the path when it exists and is not a folder, cannot be
/// created, or is held by another run.
class OutputFolder {
 public:
  static constexpr const char* kLockFileName = ".omnipitch-lock";

  explicit OutputFolder(std::string path, bool lock = false);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The run is complete: the folder stays.
  void keep() { created_ = false; }

 private:
  std::string path_;
  bool created_ = false;
  int lock_fd_ = -1;
};

}  // namespace omnipitch
