#include "omnipitch/common/file_io.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {

void writeFileAtomically(const std::string& path, const std::string& content) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(path + ": exists and is not a regular file; not replaced");
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
  }
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(path + ": write failed (" + why + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot replace (" + why + ")");
  }
}

namespace {

namespace fs = std::filesystem;

// `path` made absolute, its links and ".." resolved as far as it exists, with no trailing
// separator.
fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  if (p.filename().empty() && p != p.root_path()) p = p.parent_path();
  return p;
}

// The command names that the files in `folder` say wrote it: its owner file's, or for
// folders written before owner files, those of the files that name their command.
std::vector<std::string> folderOwners(const fs::path& folder) {
  std::error_code ec;
  const fs::path owner_file = folder / OutputFolder::kOwnerFileName;
  if (fs::is_regular_file(owner_file, ec)) {
    std::ifstream in(owner_file);
    std::string name;
    std::getline(in, name);
    if (!name.empty()) return {name};
  }
  const std::pair<const char*, std::vector<std::string>> kSignatures[] = {
      {"summary.json", {"eval", "score"}},
      {"sweep.json", {"sweep", "sweep-merge"}},
      {"truth.csv", {"render"}},
      {"twin.json", {"twin"}},
  };
  for (const auto& [file, commands] : kSignatures) {
    if (fs::exists(folder / file, ec)) return commands;
  }
  return {};
}

std::string orList(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0                  ? ""
             : i + 1 == names.size() ? " or "
                                     : ", ") +
            ("`omnipitch " + names[i] + "`");
  return text;
}

// `path`, once it is checked that `claim` may write there (OutputFolder's claim rules).
std::string claimable(std::string path, const FolderClaim& claim) {
  if (path.empty()) throw InputError("an empty output folder path");
  if (const std::string reason = systemFolderReason(path, true); !reason.empty())
    throw InputError(path + ": " + reason + "; not an output folder (name a folder of its own)");
  std::error_code ec;
  if (claim.force || !fs::is_directory(path, ec)) return path;
  const std::vector<std::string> owners = folderOwners(path);
  if (!owners.empty() && std::find(owners.begin(), owners.end(), claim.command) == owners.end())
    throw InputError(path + ": holds the results of " + orList(owners) + "; `omnipitch " +
                     claim.command +
                     "` would mix its files with them (name another folder, or give --force to "
                     "write there anyway)");
  return path;
}

}  // namespace

std::string systemFolderReason(const std::string& folder, bool whole_folder) {
  const fs::path p = resolved(folder);
  if (p == p.root_path()) return "the filesystem's root";
  std::vector<std::string> parts;
  for (const fs::path& part : p.relative_path()) parts.push_back(part.string());
  const std::string& top = parts.front();
  static const char* const kSystemTrees[] = {"bin",   "boot",  "dev",    "etc",  "lib",
                                             "lib32", "lib64", "libx32", "proc", "run",
                                             "sbin",  "srv",   "sys",    "usr",  "var"};
  for (const char* tree : kSystemTrees) {
    if (top == tree && !(top == "var" && parts.size() > 1 && parts[1] == "tmp"))
      return "in the system's folder /" + top;
  }
  if (!whole_folder) return "";
  if (parts.size() == 1) return "a folder directly under the root";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    if (p == resolved(home)) return "the home folder";
  }
  return "";
}

void checkOutputFile(const std::string& path, FileKind kind, const std::string& flag) {
  const std::string named = flag + " " + path;
  if (path.empty()) throw InputError(flag + ": an empty path; expected a file to write");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw InputError(named + ": exists and is not a regular file; not replaced");
  const fs::path folder = resolved(path).parent_path();
  if (!fs::is_directory(folder, ec))
    throw InputError(named + ": cannot write: its folder " + folder.string() + " does not exist");
  if (const std::string reason = systemFolderReason(folder.string(), false); !reason.empty())
    throw InputError(named + ": its folder is " + reason + "; not written there");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(named + ": cannot write into its folder " + folder.string() + " (" +
                     std::strerror(errno) + ")");
  if (!fs::exists(status)) return;
  std::ifstream in(path, std::ios::binary);
  std::string head(64, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.empty()) return;  // an empty file holds nothing to lose
  const char* expected = nullptr;
  if (kind == FileKind::kPng) {
    if (head.rfind("\x89PNG\r\n\x1a\n", 0) != 0) expected = "a PNG image";
  } else {
    const std::size_t first = head.find_first_not_of(" \t\r\n");
    const bool bom = head.rfind("\xEF\xBB\xBF", 0) == 0;
    const char c = bom                          ? (head.size() > 3 ? head[3] : '\0')
                   : first == std::string::npos ? '{'
                                                : head[first];
    if (c != '{' && c != '[') expected = "a JSON file";
  }
  if (expected != nullptr)
    throw InputError(named + ": exists and holds something other than " + expected +
                     "; not replaced (remove it or name another file)");
}

bool pathWithin(const std::string& inner, const std::string& outer) {
  const fs::path rel = resolved(inner).lexically_relative(resolved(outer));
  return !rel.empty() && *rel.begin() != "..";
}

void checkDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      const auto& [flag_a, path_a] = outputs[i];
      const auto& [flag_b, path_b] = outputs[j];
      if (path_a.empty() || path_b.empty()) continue;
      const std::string both = flag_a + " " + path_a + " and " + flag_b + " " + path_b;
      if (pathWithin(path_a, path_b) && pathWithin(path_b, path_a))
        throw InputError(both + ": the same file (or folder) twice; expected two outputs");
      if (pathWithin(path_a, path_b) || pathWithin(path_b, path_a))
        throw InputError(both + ": one lies inside the other; expected two separate outputs");
    }
  }
}

OutputFolder::OutputFolder(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  const fs::file_status status = fs::status(path_, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw InputError(path_ + ": exists and is not a folder");
  } else {
    if (!fs::create_directories(path_, ec) && ec)
      throw InputError(path_ + ": cannot create the folder (" + ec.message() + ")");
    created_ = true;
  }
}

// The checks come before the plain constructor's creation, so a refused folder is not made.
OutputFolder::OutputFolder(std::string path, FolderClaim claim)
    : OutputFolder(claimable(std::move(path), claim)) {
  command_ = std::move(claim.command);
  const std::string lock_path = (fs::path(path_) / kLockFileName).string();
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string why = std::strerror(errno);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    std::error_code ec;
    if (created_) fs::remove_all(path_, ec);
    created_ = false;
    throw InputError(path_ + ": in use by another run (" + why + "); not written");
  }
}

void OutputFolder::keep() {
  created_ = false;
  if (!command_.empty())
    writeFileAtomically((fs::path(path_) / kOwnerFileName).string(), command_ + "\n");
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (lock_fd_ >= 0) {
    fs::remove(fs::path(path_) / kLockFileName, ec);
    ::close(lock_fd_);  // releases the flock
  }
  // Best effort: a destructor does not throw.
  if (created_) fs::remove_all(path_, ec);
}

std::ifstream openInputFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SpecError(path + ": is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError(path + ": cannot open (" + std::strerror(errno) + ")");
  return in;
}

std::string readTextFile(const std::string& path) {
  std::ifstream in = openInputFile(path);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::string fileDigest(const std::string& path) {
  std::ifstream in = openInputFile(path);
  constexpr std::uint64_t kOffsetBasis = 14695981039346656037ull, kPrime = 1099511628211ull;
  std::uint64_t h = kOffsetBasis;
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buffer[static_cast<std::size_t>(i)]);
      h *= kPrime;
    }
  }
  if (in.bad()) throw SpecError(path + ": read failed");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace omnipitch
