#pragma once

#include <fstream>
#include <string>
#include <utility>
#include <vector>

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

/// Why `folder` may not receive a command's files, or "" when it may. Refused always: the
/// filesystem's root and the system's trees (/bin, /boot, /dev, /etc, /lib*, /proc, /run,
/// /sbin, /srv, /sys, /usr, /var but /var/tmp). With `whole_folder` (a command's output
/// folder, which it fills with files of fixed names) also every folder directly under the
/// root (/tmp, /home, /work, ...) and the home folder itself. Symbolic links and ".." are
/// resolved first: /tmp/../ is the root.
std::string systemFolderReason(const std::string& folder, bool whole_folder);

/// What an output file holds. A file already at its path must hold the same kind: a
/// calibration is not written over a frame, a mask not over a JSON file.
enum class FileKind { kJson, kPng };

/// Checks, before any work, that `path` (given by `flag`, e.g. "--out") can take a file of
/// `kind`: its folder exists and can be written, is no system folder, and what is there now
/// is a regular file of the same kind (or nothing). Throws InputError naming the flag, the
/// path and what was expected.
void checkOutputFile(const std::string& path, FileKind kind, const std::string& flag);

/// Whether `inner` is `outer` or lies inside it, once both are resolved (as
/// systemFolderReason resolves them).
bool pathWithin(const std::string& inner, const std::string& outer);

/// Throws InputError when two of the named outputs (flag, path) are one file or folder, or
/// one lies inside the other (a report written into the output folder it names as input).
void checkDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

/// Which command may write into a folder: the command's name as typed ("eval", "calib
/// bootstrap"), and whether a folder that holds another command's results is taken anyway.
struct FolderClaim {
  std::string command;
  bool force = false;
};

/// An output folder that a failed run does not leave behind: created if missing, and
/// removed with what was written into it when the guard goes out of scope before keep()
/// (a folder that existed before is left as it is). Throws InputError naming the path when
/// it exists and is not a folder or cannot be created.
///
/// With a claim (a command's output folder) the folder is first checked, before anything
/// is created: no system folder (systemFolderReason), and, unless the claim forces it, no
/// folder that holds another command's results — as its owner file kOwnerFileName says
/// (written at keep()), or, for folders written before owner files, as the files that
/// name their command say (summary.json: eval or score; sweep.json: sweep or sweep-merge;
/// truth.csv: render; twin.json: twin). Then the run holds the folder (an flock on its file
/// kLockFileName, removed when the guard goes): a second run given it, of this command or
/// any other, is refused rather than interleaved with it.
class OutputFolder {
 public:
  static constexpr const char* kLockFileName = ".omnipitch-lock";
  static constexpr const char* kOwnerFileName = ".omnipitch-owner";

  explicit OutputFolder(std::string path);
  OutputFolder(std::string path, FolderClaim claim);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The run is complete (or what it wrote is a valid partial result): the folder stays
  /// and, with a claim, its owner file names the command.
  void keep();

 private:
  std::string path_;
  std::string command_;  // empty: no claim
  bool created_ = false;
  int lock_fd_ = -1;
};

}  // namespace omnipitch
