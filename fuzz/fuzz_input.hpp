#pragma once
// What the fuzz targets share: the input written to a file (the readers take paths, as the
// command line gives them), and the errors a reader may answer bad input with. Any other
// exception escaping a target (an nlohmann::json type error, std::out_of_range, a
// std::bad_alloc past libFuzzer's malloc limit) is a finding: a message that names no file
// and no field, or a size the input was let set.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "omnipitch/common/error.hpp"

namespace omnipitch::fuzz {

// A folder of this process's own for the inputs: in memory where there is /dev/shm.
inline const std::filesystem::path& scratchFolder() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm")
                                           ? "/dev/shm"
                                           : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("omnipitch-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `size` bytes at `data` to the file `name` of the scratch folder; returns its path.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = (scratchFolder() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `read` and lets only the errors of the project's contract for bad input end it
// quietly: InputError (SpecError is one: bad data naming the file and the field, a bad
// value, an unreadable file). An InternalError or any other exception is a bug, and the
// fuzzer stops on it.
template <typename Read>
void expectCleanErrors(Read read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

}  // namespace omnipitch::fuzz
