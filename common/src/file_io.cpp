#include "omnipitch/common/file_io.hpp"

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>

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

OutputFolder::OutputFolder(std::string path, bool lock) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path_, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw InputError(path_ + ": exists and is not a folder");
  } else {
    if (!fs::create_directories(path_, ec) && ec)
      throw InputError(path_ + ": cannot create the folder (" + ec.message() + ")");
    created_ = true;
  }
  if (!lock) return;
  const std::string lock_path = (fs::path(path_) / kLockFileName).string();
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string why = std::strerror(errno);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    if (created_) fs::remove_all(path_, ec);
    created_ = false;
    throw InputError(path_ + ": in use by another run (" + why + "); not written");
  }
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (lock_fd_ >= 0) {
    std::filesystem::remove(std::filesystem::path(path_) / kLockFileName, ec);
    ::close(lock_fd_);  // releases the flock
  }
  // Best effort: a destructor does not throw.
  if (created_) std::filesystem::remove_all(path_, ec);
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
