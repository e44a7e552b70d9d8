// The calibration sources of `calib fit` and `calib import-ocam`: the first byte picks the
// reader (radial samples CSV, distance table, distance table with pixels, OCamCalib
// file), the rest is the file.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>

#include "fuzz_input.hpp"
#include "omnipitch/calib/distance_table.hpp"
#include "omnipitch/calib/ocam.hpp"

using namespace omnipitch;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string path = fuzz::writeInput(data + 1, size - 1, "source.txt");
  const Eigen::Vector2d center(320, 240);
  fuzz::expectCleanErrors([&] {
    switch (data[0] % 4) {
      case 0:
        readRadialSamplesCsv(path);
        break;
      case 1:
        readDistanceTable(path, std::nullopt, center, 0.001, 10.0);
        break;
      case 2:
        readDistanceTablePixels(path, Eigen::Vector2d(100, 50), center, 1.0, 10.0);
        break;
      default:
        ocamRadialSamples(readOcamModel(path), 0.75, 10.0);
    }
  });
  return 0;
}
