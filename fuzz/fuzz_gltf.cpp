// The glTF loader (robots, the camera robot's body, goals): the input is the .gltf file.

#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "omnipitch/sim/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = omnipitch::fuzz::writeInput(data, size, "asset.gltf");
  omnipitch::fuzz::expectCleanErrors([&] { omnipitch::loadGltfMesh(path); });
  return 0;
}
