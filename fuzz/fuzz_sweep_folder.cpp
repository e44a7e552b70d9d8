// The sweep folder reader of `sweep-merge`: the input is sweep.json and points.json, split
// at the first zero byte, merged into a folder of their own.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "fuzz_input.hpp"
#include "omnipitch/harness/sweep.hpp"

using namespace omnipitch;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* split = std::find(data, data + size, 0);
  const std::filesystem::path dir = fuzz::scratchFolder() / "shard";
  std::filesystem::create_directories(dir);
  fuzz::writeInput(data, static_cast<std::size_t>(split - data), "shard/sweep.json");
  const std::size_t rest =
      split == data + size ? 0 : static_cast<std::size_t>(data + size - split - 1);
  fuzz::writeInput(split + (rest ? 1 : 0), rest, "shard/points.json");
  const std::filesystem::path out = fuzz::scratchFolder() / "merged";
  fuzz::expectCleanErrors(
      [&] { mergeSweeps({dir.string()}, out.string(), /*allow_partial=*/true); });
  std::filesystem::remove_all(out);
  return 0;
}
